# benchmarks for generator (run bench/generator/run.sh; never part of meson test)
bench_gen_step = executable('bench_gen_step', 'bench_step.c', dependencies : epivae_dep)
