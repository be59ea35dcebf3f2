# core/model: the energies: 2D APE, 3D prisms (VAE), the projected model, their Hessians, the mean-field theory.
model_lib = static_library('ev_model',
  files('ape.c', 'prism.c', 'vae.c', 'projected.c', 'hessian.c', 'hessian_asym.c', 'theory.c'),
  dependencies : [mesh_dep, sparse_dep, m_dep, gsl_dep])
model_dep = declare_dependency(include_directories : include_directories('.'),
  dependencies : [mesh_dep, sparse_dep, gsl_dep])
