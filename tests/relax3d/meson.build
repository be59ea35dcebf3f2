# tests for relax3d
mktissue = executable('mktissue', 'mktissue.c', dependencies : epivae_dep)
