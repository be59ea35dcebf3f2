# The package's own files (LICENSE, CITATION.cff) against meson.build.
test('package_files', find_program('sh'),
  args : [files('test_package_files.sh')],
  env : test_env, suite : 'package', timeout : 30)
