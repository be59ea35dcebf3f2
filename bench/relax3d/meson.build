# benchmarks for relax3d: run on demand, bench/relax3d/run.sh [BUILD_DIR] [SAMPLE]
# sparse LDL^T speed on tissue Hessians: build/bench/relax3d/bench_sparse [TISSUE.h5 [REPS [LAYERS]]]
bench_sparse = executable('bench_sparse', 'bench_sparse.c', dependencies : epivae_dep)
