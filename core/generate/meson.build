# core/generate: sample preparation: OU line tensions, the melt/quench/relax integrator, its checkpoints, the search for a target d.
generate_lib = static_library('ev_generate', files('ou.c', 'ou_x8.c', 'zig.c', 'integrate.c', 'integrate_io.c',
  'target.c', 'generate_io.c'),
  dependencies : [model_dep, io_dep, m_dep, gsl_dep])
generate_dep = declare_dependency(include_directories : include_directories('.'),
  dependencies : [model_dep, io_dep, gsl_dep])
