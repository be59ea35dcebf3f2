# Tests, one folder per part; each test asserts physics or a contract.
test_env = environment()
test_env.set('EPIVAE_BUILD', meson.project_build_root())
test_env.set('EPIVAE_SOURCE', meson.project_source_root())
subdir('core')
subdir('generator')
subdir('relax3d')
subdir('analysis')
subdir('hardening')
