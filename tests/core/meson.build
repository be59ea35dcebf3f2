foreach name : ['test_lattice', 'test_geom_grad', 'test_tissue_io', 'test_theory']
  test(name, executable(name, name + '.c', dependencies : epivae_dep), env : test_env, suite : 'core')
endforeach
