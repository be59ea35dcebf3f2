# tests for relax3d
mktissue = executable('mktissue', 'mktissue.c', dependencies : epivae_dep)
foreach name : ['test_vae_grad', 'test_prism', 'test_hex_physics', 'test_minimizers', 'test_sweep_io', 'test_hessian', 'test_resolution', 'test_newton_check', 'test_newton_asym', 'test_freebox', 'test_decide']
  test(name, executable(name, name + '.c', dependencies : epivae_dep), env : test_env, suite : 'relax3d')
endforeach
test_cusps = executable('test_cusps', 'test_cusps.c', dependencies : epivae_dep)
test('test_cusps', find_program('test_cusps.sh'), env : test_env, suite : 'relax3d',
     depends : [test_cusps, epivae_generate], timeout : 300)
test('test_cli', find_program('test_cli.sh'), env : test_env, suite : 'relax3d', depends : [mktissue, relax3d_exe],
     timeout : 300)
test('test_critical', find_program('test_critical.sh'), env : test_env, suite : 'relax3d',
     depends : [relax3d_exe, epivae_generate, epivae_analyze], timeout : 300)
test('test_cusp_cascade', find_program('test_cusp_cascade.sh'), env : test_env, suite : 'relax3d',
     depends : [relax3d_exe, epivae_generate], timeout : 120)
test('test_checkpoint', find_program('test_checkpoint.sh'), env : test_env, suite : 'relax3d',
     depends : [relax3d_exe, epivae_generate], timeout : 300)
test('test_band', find_program('test_band.sh'), env : test_env, suite : 'relax3d',
     depends : [relax3d_exe, epivae_generate, epivae_analyze], timeout : 300)
