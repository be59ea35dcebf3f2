# tests for generator
foreach name : ['test_ape_grad', 'test_t1', 'test_ou', 'test_integrate', 'test_target']
  test(name, executable(name, name + '.c', dependencies : epivae_dep),
       env : test_env, suite : 'generator', timeout : 120)
endforeach
sh = find_program('sh')
test('test_generate_tool', sh,
     args : [files('test_generate_tool.sh'), epivae_generate, files('h5cmp.py')],
     env : test_env, suite : 'generator', timeout : 300, is_parallel : false)
test('test_t1_log', sh,
     args : [files('test_t1_log.sh'), epivae_generate],
     env : test_env, suite : 'generator', timeout : 300)
