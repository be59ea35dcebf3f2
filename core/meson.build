# libepivae: the layers below, one static library each, linked whole into one installed library.
# Each layer compiles against its own headers and the include directories of the layers under it
# (docs/architecture.md), so an include of a higher layer's header does not build.
subdir('base')
subdir('mesh')
subdir('io')
subdir('sparse')
subdir('minimize')
subdir('model')
subdir('generate')
subdir('relax')
subdir('analyze')

core_ext_deps = [m_dep, gsl_dep, fftw_dep, hdf5_dep, hdf5_hl_dep, metis_dep]

epivae_lib = library('epivae',
  link_whole : [base_lib, mesh_lib, io_lib, sparse_lib, minimize_lib, model_lib, generate_lib, relax_lib,
                analyze_lib],
  dependencies : core_ext_deps,
  install : true)

# The tools and tests see every layer's headers (epivae.h includes them all).
epivae_dep = declare_dependency(link_with : epivae_lib,
  include_directories : include_directories('.'),
  dependencies : [base_dep, mesh_dep, io_dep, sparse_dep, minimize_dep, model_dep, generate_dep, relax_dep,
                  analyze_dep] + core_ext_deps)
