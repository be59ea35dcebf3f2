# libepivae: everything the tools share, once.
core_sources = files('error.c', 'cpu.c', 'tissue.c', 'tissue_contract.c', 'geom.c', 'h5.c', 'tissue_io.c', 'cli.c', 'theory.c')
# Generator physics: 2D APE energy, OU tensions, T1 transitions, integrator.
core_sources += files('ape.c', 'ou.c', 'ou_x8.c', 't1.c', 'integrate.c')
# Relaxer physics: 3D prism geometry, VAE and projected energies, minimizers, theory, sweep I/O.
core_sources += files('prism.c', 'vae.c', 'projected.c', 'minimize.c', 'lbfgs.c', 'qn_pairs.c', 'sparse.c', 'sparse_order.c', 'sparse_symbolic.c', 'sparse_factor.c', 'hessian.c', 'hessian_asym.c', 'newton.c', 'sweep_io.c', 'relax.c', 'relax_cusp.c')
# Analysis: statistics, structure factor, fits.
core_sources += files('tissue_stats.c', 'structure.c', 'atable.c', 'sweep_analysis.c', 'fit.c')

# EV_VERSION (epivae.h) = meson.build's project version, so tools, files and meson agree
ev_version_h = configure_file(input : 'ev_version.h.in', output : 'ev_version.h',
  configuration : {'VERSION' : meson.project_version()})

epivae_lib = library('epivae', core_sources, ev_version_h,
  dependencies : [m_dep, gsl_dep, fftw_dep, hdf5_dep, hdf5_hl_dep, metis_dep],
  install : true)

epivae_dep = declare_dependency(link_with : epivae_lib,
  include_directories : include_directories('.'),
  dependencies : [m_dep, gsl_dep, fftw_dep, hdf5_dep, hdf5_hl_dep, metis_dep])
