# The workflow (workflow/Snakefile): its smallest rule chain run end to end in a temporary folder.
test('workflow', find_program('sh'),
  args : [files('test_workflow.sh')],
  env : test_env, suite : 'workflow', timeout : 120)
# The workflow through a throwaway one-node Slurm (workflow/slurm/test-one-node.sh, ~10 min, root):
# suite slurm, run only with EPIVAE_SLURM_TEST=1 (skipped otherwise), alone (it times both cores).
test('workflow-slurm', find_program('sh'),
  args : [files('test_slurm.sh')],
  env : test_env, suite : 'slurm', timeout : 3600, is_parallel : false)
# The ensemble rules (workflow/rules/ensemble.smk) on a tiny ensemble-quick: table, page, resumption.
test('workflow-ensemble', find_program('sh'),
  args : [files('test_ensemble.sh')],
  env : test_env, suite : 'workflow', timeout : 300)
# The paper-method rules (workflow/rules/paper_method.smk) on a 36-cell sample: table, screen, P(n).
test('workflow-paper-method', find_program('sh'),
  args : [files('test_paper_method.sh')],
  env : test_env, suite : 'workflow', timeout : 120)
