# core/minimize: local minimizers of a flat objective: FIRE, GSL CG/BFGS, Euler, L-BFGS, sparse Newton.
minimize_lib = static_library('ev_minimize',
  files('objective.c', 'qn_pairs.c', 'lbfgs.c', 'newton.c', 'minimize.c'),
  dependencies : [sparse_dep, m_dep, gsl_dep])
minimize_dep = declare_dependency(include_directories : include_directories('.'),
  dependencies : [sparse_dep, gsl_dep])
