# core/mesh: the periodic 2D tissue (vertices, edges, cells), its consistency contract, geometry, T1 transitions.
mesh_lib = static_library('ev_mesh', files('tissue.c', 'tissue_contract.c', 'geom.c', 't1.c'),
  dependencies : [base_dep, m_dep])
mesh_dep = declare_dependency(include_directories : include_directories('.'), dependencies : [base_dep])
