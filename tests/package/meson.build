# The package's own files (LICENSE, CITATION.cff) against meson.build.
test('package_files', find_program('sh'),
  args : [files('test_package_files.sh')],
  env : test_env, suite : 'package', timeout : 30)
# `meson install --destdir`, then a C program built against it with pkg-config (test_install.sh).
install_env = environment({'EPIVAE_BUILD' : meson.project_build_root(),
  'EPIVAE_SOURCE' : meson.project_source_root(), 'EPIVAE_VERSION' : meson.project_version()})
install_env.set('EPIVAE_PREFIX', get_option('prefix'))
install_env.set('EPIVAE_LIBDIR', get_option('libdir'))
install_env.set('EPIVAE_INCLUDEDIR', get_option('includedir'))
install_env.set('EPIVAE_BINDIR', get_option('bindir'))
install_env.set('EPIVAE_MANDIR', get_option('mandir'))
install_env.set('EPIVAE_DATADIR', get_option('datadir'))
install_env.set('EPIVAE_CC', ' '.join(cc.cmd_array()))
install_env.set('EPIVAE_HELP2MAN', help2man.found() ? 'yes' : 'no')
# a sanitized library needs its runtime in the program built against it
install_env.set('EPIVAE_SANITIZE', get_option('b_sanitize'))
test('install', find_program('sh'),
  args : [files('test_install.sh')],
  env : install_env, suite : 'package', timeout : 300)
# find_package(epivae) from a tiny CMake project against the --destdir install (skipped without cmake)
test('install_cmake', find_program('sh'),
  args : [files('test_cmake.sh')],
  env : install_env, suite : 'package', timeout : 300)
