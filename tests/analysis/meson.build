# tests for analysis
foreach name : ['test_tissue_stats', 'test_sweep_analysis', 'test_fit']
  test(name, executable(name, name + '.c', dependencies : epivae_dep), env : test_env, suite : 'analysis')
endforeach
