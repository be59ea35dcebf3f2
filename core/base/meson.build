# core/base: error status and messages, CPU feature checks, command-line parsing helpers, the version.
# EV_VERSION (epivae.h) = meson.build's project version, so tools, files and meson agree
ev_version_h = configure_file(input : 'ev_version.h.in', output : 'ev_version.h',
  configuration : {'VERSION' : meson.project_version()})
# ev_build_describe(): `git describe` of the tree, refreshed at every build (the version outside git)
ev_build_c = vcs_tag(input : 'build.c.in', output : 'build.c',
  command : ['git', '-C', meson.project_source_root(), 'describe', '--tags', '--always', '--dirty'],
  fallback : meson.project_version())
base_lib = static_library('ev_base', files('error.c', 'cpu.c', 'cli.c'), ev_build_c, ev_version_h,
  dependencies : [m_dep])
base_dep = declare_dependency(include_directories : include_directories('.'), sources : ev_version_h)
