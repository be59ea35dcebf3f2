# The Python tools, installed beside the C tools (epivae-import needs the python/epivae package:
# `pip install ./python`, docs/python.md).
install_data('epivae-xdmf', 'epivae-import', install_dir : get_option('bindir'),
  install_mode : 'rwxr-xr-x')
