# epivae-relax3d: the thin tool over core/relax/relax.c (docs/relax3d.md).
relax3d_exe = executable('epivae-relax3d', 'main.c', dependencies : epivae_dep, install : true,
  install_rpath : tool_rpath)
