# core/relax: the relaxer's driver: one state, its minimization, collapsed sides (cusps), quasistatic sweeps
# and their checkpoints.
relax_lib = static_library('ev_relax', files('relax.c', 'relax_decide.c', 'relax_sweep.c', 'relax_ckpt_io.c'),
  dependencies : [model_dep, minimize_dep, io_dep, m_dep, gsl_dep])
relax_dep = declare_dependency(include_directories : include_directories('.'),
  dependencies : [model_dep, minimize_dep, io_dep, gsl_dep])
