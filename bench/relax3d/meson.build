# benchmarks for relax3d
