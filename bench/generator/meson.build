# benchmarks for generator
