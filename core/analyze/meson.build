# core/analyze: tissue statistics, structure factor, sweep analysis, fits, result tables.
analyze_lib = static_library('ev_analyze',
  files('tissue_stats.c', 'structure.c', 'atable.c', 'sweep_analysis.c', 'fit.c', 'meanfield.c', 'ensemble.c', 'ensemble_io.c'),
  dependencies : [model_dep, io_dep, m_dep, gsl_dep, fftw_dep])
analyze_dep = declare_dependency(include_directories : include_directories('.'),
  dependencies : [model_dep, io_dep, gsl_dep, fftw_dep])
