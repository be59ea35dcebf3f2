project('epivae', 'c',
  version : '0.6.0',
  license : 'MIT',
  meson_version : '>= 1.0',
  default_options : ['c_std=c11', 'warning_level=2', 'buildtype=debugoptimized',
                    'pkgconfig.relocatable=true'])

cc = meson.get_compiler('c')
add_project_arguments('-D_POSIX_C_SOURCE=200809L', language : 'c')

m_dep = cc.find_library('m', required : true)
gsl_dep = dependency('gsl')
fftw_dep = dependency('fftw3')
hdf5_dep = dependency('hdf5', language : 'c')
# The HDF5 high-level library (file images); meson's hdf5 dependency may or may not carry it.
hdf5_hl_dep = cc.find_library('hdf5_serial_hl', required : false)
if not hdf5_hl_dep.found()
  hdf5_hl_dep = cc.find_library('hdf5_hl', required : true)
endif
# METIS (nested-dissection order of the sparse Newton factor); Debian ships no pkg-config file.
metis_dep = dependency('metis', required : false)
if not metis_dep.found()
  metis_dep = cc.find_library('metis', has_headers : ['metis.h'], required : true)
endif

# The installed tools find the installed library from their own place ($ORIGIN-relative RUNPATH),
# so an install under any --prefix runs without LD_LIBRARY_PATH, and a moved tree still does.
tool_rpath = '$ORIGIN/' + run_command(find_program('python3'), '-c',
  'import os, sys; print(os.path.relpath(os.path.join(*sys.argv[1:3]), os.path.join(sys.argv[1], sys.argv[3])))',
  get_option('prefix'), get_option('libdir'), get_option('bindir'), check : true).stdout().strip()

subdir('core')
subdir('generator')
subdir('relax3d')
subdir('analysis')
subdir('tools')
subdir('share')
subdir('tests')
subdir('bench')
