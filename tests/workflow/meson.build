# The workflow (workflow/Snakefile): its smallest rule chain run end to end in a temporary folder.
test('workflow', find_program('sh'),
  args : [files('test_workflow.sh')],
  env : test_env, suite : 'workflow', timeout : 120)
