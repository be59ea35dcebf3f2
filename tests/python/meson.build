# The Python package (python/epivae) and tools/epivae-import, checked against the C tools.
python_cases = {
  'python-roundtrip' : 'roundtrip',
  'python-tyssue' : 'tyssue',
  'python-cellgpu' : 'cellgpu',
  'python-read' : 'read',
  'python-import-text' : 'text',
  'python-install' : 'install',
  'python-tables' : 'tables',
  'python-plot' : 'plot',
  'python-notebook' : 'notebook',
}
foreach name, case : python_cases
  test(name, find_program('/usr/bin/python3'),
    args : [files('test_python.py'), case],
    env : test_env, suite : 'python', timeout : 300,
    depends : [epivae_analyze, relax3d_exe, epivae_generate])
endforeach
# Self-describing datasets: units, descriptions, integer types, dimension scales, P_n in --json.
test('python-describe', find_program('/usr/bin/python3'),
  args : [files('test_describe.py'), analysis_write_fixtures.full_path()],
  env : test_env, suite : 'python', timeout : 300,
  depends : [epivae_analyze, relax3d_exe, epivae_generate, analysis_write_fixtures])
