# benchmarks for analysis
