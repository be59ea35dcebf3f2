# Tests of the helper commands in tools/.
test('xdmf', find_program('sh'),
  args : [files('test_xdmf.sh'), write_sample, files('../../tools/epivae-xdmf'), files('check_xdmf.py')],
  env : test_env, suite : 'tools', timeout : 180)
# One option grammar: the table of issue 20 (-h, --opt=value, prefixes, -oFILE, --output, --, -o - to a
# terminal, --progress) for the three tools, printed with yes/no per cell; fails on any no.
test('cli_table', find_program('/usr/bin/python3'), args : [files('test_cli_table.py'), meson.project_build_root()],
  depends : [epivae_generate, relax3d_exe, epivae_analyze], env : test_env, suite : 'tools', timeout : 300)
# The command attribute is the effective command: each tool's stored command, run again, gives the same
# datasets; a missed --target-d exits 3 without a file, --keep-closest writes it.
test('command_reproduces', find_program('/usr/bin/python3'),
  args : [files('test_command.py'), meson.project_build_root()],
  depends : [epivae_generate, relax3d_exe, epivae_analyze], env : test_env, suite : 'tools', timeout : 300)
# Every tool's --help (no unexpanded macro or placeholder), man page (SYNOPSIS, OPTIONS with every listed
# option) and completion (exactly the listed options).
test('help_man_completion', find_program('/usr/bin/python3'),
  args : [files('test_help.py'), meson.project_build_root(), meson.project_source_root()],
  depends : [epivae_generate, relax3d_exe, epivae_analyze] + epivae_completions + epivae_man_pages,
  env : test_env, suite : 'tools', timeout : 120)
