# The Python tools, installed beside the C tools, and the package they run (python/epivae) into the
# prefix's Python folder, where the tools find it from their own place: a meson install is whole.
# (pip install ./python puts the same commands on PATH as console scripts: docs/python.md.)
install_data('epivae-xdmf', 'epivae-import', install_dir : get_option('bindir'),
  install_mode : 'rwxr-xr-x')
py_inst = import('python').find_installation('/usr/bin/python3')
epivae_py_sources = files('../python/epivae/__init__.py', '../python/epivae/__main__.py',
    '../python/epivae/cellgpu.py', '../python/epivae/cli.py', '../python/epivae/files.py',
    '../python/epivae/geometry.py', '../python/epivae/importer.py', '../python/epivae/plot.py',
    '../python/epivae/tables.py',
    '../python/epivae/text.py',
    '../python/epivae/topology.py', '../python/epivae/tyssue.py', '../python/epivae/xdmf.py')
py_inst.install_sources(epivae_py_sources, subdir : 'epivae', pure : true)
