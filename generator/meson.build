# epivae-generate: thin tool over libepivae (ev_integrate and friends).
epivae_generate = executable('epivae-generate', 'main.c', dependencies : epivae_dep, install : true,
  install_rpath : tool_rpath)
