# Hardening: damaged-input corpus against the readers (issue 6).
write_sample = executable('write_sample', 'write_sample.c', dependencies : epivae_dep)
check_reader = executable('check_reader', 'check_reader.c', dependencies : epivae_dep)
test('reader_corpus', find_program('sh'),
  args : [files('reader_corpus.sh'), write_sample, check_reader, files('make_corpus.py')],
  env : test_env, suite : 'hardening', timeout : 300)
test('faults', find_program('sh'),
  args : [files('test_faults.sh'), epivae_generate, relax3d_exe, epivae_analyze],
  env : test_env, suite : 'hardening', timeout : 300, is_parallel : false)
test('valgrind_pipeline', find_program('sh'),
  args : [files('test_valgrind.sh'), epivae_generate, relax3d_exe, epivae_analyze],
  env : test_env, suite : 'hardening', timeout : 600)
test('tools_corpus', find_program('sh'),
  args : [files('tools_corpus.sh'), write_sample, files('make_corpus.py'), relax3d_exe, epivae_analyze],
  env : test_env, suite : 'hardening', timeout : 1800)
