# epivae-analyze: a thin tool over libepivae (docs/analysis.md).
epivae_analyze = executable('epivae-analyze', 'main.c', dependencies : epivae_dep, install : true,
  install_rpath : tool_rpath)
