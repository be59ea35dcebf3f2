# Benchmarks: built with the project, run on demand (never by meson test):
#   meson compile -C build && bench/<part>/run.sh
subdir('generator')
subdir('relax3d')
subdir('analysis')
