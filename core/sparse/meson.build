# core/sparse: sparse symmetric matrices and their supernodal LDL^T factor (METIS order).
sparse_lib = static_library('ev_sparse', files('sparse.c', 'sparse_order.c', 'sparse_symbolic.c', 'sparse_factor.c'),
  dependencies : [base_dep, m_dep, metis_dep])
sparse_dep = declare_dependency(include_directories : include_directories('.'), dependencies : [base_dep])
