# tests for analysis
foreach name : ['test_tissue_stats', 'test_sweep_analysis', 'test_fit', 'test_meanfield']
  test(name, executable(name, name + '.c', dependencies : epivae_dep), env : test_env, suite : 'analysis')
endforeach
analysis_write_fixtures = executable('write_fixtures', 'write_fixtures.c', dependencies : epivae_dep)
test('test_analyze_cli', find_program('test_analyze_cli.sh'),
  args : [epivae_analyze.full_path(), analysis_write_fixtures.full_path()],
  depends : [epivae_analyze, analysis_write_fixtures], env : test_env, suite : 'analysis')
# end to end with the real generator and relaxer (pipes: generate | relax3d | analyze)
test('test_pipeline', find_program('test_pipeline.sh'),
  args : [epivae_generate.full_path(), relax3d_exe.full_path(), epivae_analyze.full_path()],
  depends : [epivae_generate, relax3d_exe, epivae_analyze], env : test_env, suite : 'analysis')
# --ensemble over real p0 sweeps of three 8x8 samples, aggregates recomputed in Python
test('test_ensemble', find_program('test_ensemble.sh'),
  args : [epivae_generate.full_path(), relax3d_exe.full_path(), epivae_analyze.full_path()],
  depends : [epivae_generate, relax3d_exe, epivae_analyze], env : test_env, suite : 'analysis', timeout : 300)
# q* against its polygon bound on every committed result (values pages, kept ensemble samples)
test('test_qstar_bound', find_program('/usr/bin/python3'), args : [files('test_qstar_bound.py')], env : test_env,
  suite : 'analysis')
