# core/generate: sample preparation: OU line tensions and the melt/quench/relax integrator, its checkpoints.
generate_lib = static_library('ev_generate', files('ou.c', 'ou_x8.c', 'zig.c', 'integrate.c', 'integrate_io.c'),
  dependencies : [model_dep, io_dep, m_dep, gsl_dep])
generate_dep = declare_dependency(include_directories : include_directories('.'),
  dependencies : [model_dep, io_dep, gsl_dep])
