# tests for analysis
foreach name : ['test_tissue_stats']
  test(name, executable(name, name + '.c', dependencies : epivae_dep), env : test_env, suite : 'analysis')
endforeach
