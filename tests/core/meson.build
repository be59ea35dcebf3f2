foreach name : ['test_lattice', 'test_geom_grad', 'test_tissue_io', 'test_theory']
  test(name, executable(name, name + '.c', dependencies : epivae_dep), env : test_env, suite : 'core')
endforeach
# the layering of core/ (docs/architecture.md): no include of a higher layer, HDF5 only on the file side
test('check_layers', find_program('check_layers.py'), args : [meson.project_source_root()], suite : 'core')
# no circle of uses between the .c files of one layer; the checker's own test on a made-up tree
test('check_circles', find_program('check_circles.py'), args : [meson.project_source_root()], suite : 'core')
test('check_circles_self', find_program('check_circles.py'), args : ['--self-test'], suite : 'core')
