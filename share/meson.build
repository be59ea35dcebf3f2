# Made at build time from the tools' --help: man pages (help2man, when installed) and bash
# completions, installed under share/man/man1 and share/bash-completion/completions.
python3 = find_program('python3')
help2man = find_program('help2man', required : false)
epivae_tools = {
  'epivae-generate' : [epivae_generate, 'prepare a disordered periodic 2D tissue (SM II)'],
  'epivae-relax3d' : [relax3d_exe, 'relax a tissue as 3D VAE prisms or in the projected model over a sweep'],
  'epivae-analyze' : [epivae_analyze, 'analyse epivae tissue and sweep files'],
  'epivae-xdmf' : [files('../tools/epivae-xdmf'), 'write an XDMF file so ParaView opens an epivae file'],
  'epivae-import' : [files('../tools/epivae-import'), 'make an epivae tissue from tyssue, cellGPU or text'],
}
epivae_completions = []
epivae_man_pages = []
foreach name, t : epivae_tools
  if help2man.found()
    # --version-string: the project's version (the C tools add their git describe); make-man.py adds
    # the OPTIONS section help2man makes only under a heading 'Options:'
    epivae_man_pages += custom_target(name + '.1', output : name + '.1',
      command : [python3, files('make-man.py'), help2man, '--no-info', '--locale=C.UTF-8', '--version-string=' + meson.project_version(),
                 '--name=' + t[1], '--output=@OUTPUT@', t[0]],
      depend_files : epivae_py_sources,
      build_by_default : true, install : true,
      install_dir : get_option('mandir') / 'man1')
  endif
  epivae_completions += custom_target(name + '-completion', output : name,
    command : [python3, files('make-completion.py'), name, t[0], '@OUTPUT@'],
    depend_files : epivae_py_sources,
    build_by_default : true, install : true,
    install_dir : get_option('datadir') / 'bash-completion' / 'completions')
endforeach
