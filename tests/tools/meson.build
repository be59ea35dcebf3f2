# Tests of the helper commands in tools/.
test('xdmf', find_program('sh'),
  args : [files('test_xdmf.sh'), write_sample, files('../../tools/epivae-xdmf'), files('check_xdmf.py')],
  env : test_env, suite : 'tools', timeout : 180)
