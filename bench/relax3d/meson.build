# benchmarks for relax3d: run on demand, bench/relax3d/run.sh [BUILD_DIR] [SAMPLE]
