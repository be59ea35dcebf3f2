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
  version : meson.project_version(),
  soversion : meson.project_version().split('.')[0],
  install : true)

# The public headers, installed under include/epivae/: epivae.h and every header it includes
# (ev_modules.h, each layer's ev_*.h, the generated ev_version.h). The solvers' internals stay
# private: the sparse factorization, L-BFGS, Newton, the Hessians, the *_impl.h files, qn_pairs.h.
install_headers('epivae.h', 'ev_modules.h', ev_version_h,
  files('base/ev_error.h', 'base/ev_cpu.h', 'base/ev_cli.h',
        'mesh/ev_tissue.h', 'mesh/ev_geom.h', 'mesh/ev_t1.h',
        'io/ev_h5.h', 'io/ev_tissue_io.h', 'io/ev_sweep.h', 'io/ev_sweep_io.h',
        'minimize/ev_objective.h', 'minimize/ev_minimize.h',
        'model/ev_ape.h', 'model/ev_prism.h', 'model/ev_vae.h', 'model/ev_projected.h',
        'model/ev_theory.h',
        'generate/ev_ou.h', 'generate/ev_integrate.h', 'generate/ev_integrate_io.h',
        'generate/ev_target.h', 'generate/ev_generate_io.h',
        'relax/ev_relax.h',
        'analyze/ev_tissue_stats.h', 'analyze/ev_structure.h', 'analyze/ev_atable.h',
        'analyze/ev_sweep_analysis.h', 'analyze/ev_fit.h', 'analyze/ev_meanfield.h',
        'analyze/ev_ensemble.h'),
  subdir : 'epivae')

# epivae.pc: `pkg-config --cflags --libs epivae`. The installed headers include <hdf5.h>,
# and <gsl/...>, so HDF5 and GSL are public requirements. The file is relocatable (project default
# option pkgconfig.relocatable): a tree installed with --destdir and moved works as it is.
import('pkgconfig').generate(epivae_lib,
  name : 'epivae',
  description : 'Planar epithelia with volume- and area elasticity: tissues, 3D VAE relaxer, analysis',
  subdirs : 'epivae',
  requires : ['hdf5', 'gsl'])

# The tools and tests see every layer's headers (epivae.h includes them all).
epivae_dep = declare_dependency(link_with : epivae_lib,
  include_directories : include_directories('.'),
  dependencies : [base_dep, mesh_dep, io_dep, sparse_dep, minimize_dep, model_dep, generate_dep, relax_dep,
                  analyze_dep] + core_ext_deps)

# epivaeConfig.cmake and epivaeConfigVersion.cmake under LIBDIR/cmake/epivae: find_package(epivae)
# (a CMake project such as cellGPU), target epivae::epivae. Relocatable like epivae.pc.
cmake_dir = get_option('libdir') / 'cmake' / 'epivae'
cmake_conf = configuration_data({
  'VERSION' : meson.project_version(),
  'SOVERSION' : meson.project_version().split('.')[0],
  'LIBDIR' : get_option('libdir'),
  'INCLUDEDIR' : get_option('includedir'),
  'TO_PREFIX' : run_command(find_program('python3'), '-c',
    'import os, sys; print(os.path.relpath("/p", os.path.join("/p", sys.argv[1])))', cmake_dir,
    check : true).stdout().strip(),
})
configure_file(input : 'epivaeConfig.cmake.in', output : 'epivaeConfig.cmake',
  configuration : cmake_conf, install_dir : cmake_dir)
import('cmake').write_basic_package_version_file(name : 'epivae', version : meson.project_version(),
  compatibility : 'SameMajorVersion', install_dir : cmake_dir)
