# core/io: the HDF5 file contract (docs/FORMAT*.md): HDF5 helpers, tissue and sweep files, the sweep table.
io_lib = static_library('ev_io', files('h5.c', 'tissue_io.c', 'sweep.c', 'sweep_io.c'),
  dependencies : [mesh_dep, m_dep, hdf5_dep, hdf5_hl_dep])
io_dep = declare_dependency(include_directories : include_directories('.'),
  dependencies : [mesh_dep, hdf5_dep, hdf5_hl_dep])
