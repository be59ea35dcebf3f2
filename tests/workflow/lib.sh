# Sourced by the workflow tests (tag=NAME; . lib.sh): SRC and BUILD from EPIVAE_SOURCE and EPIVAE_BUILD,
# exit 77 (skipped) without snakemake or Debian's h5py and matplotlib, and a fresh temporary
# folder (removed on exit) as the working directory.
SRC=${EPIVAE_SOURCE:?EPIVAE_SOURCE not set}
BUILD=${EPIVAE_BUILD:?EPIVAE_BUILD not set}
command -v snakemake >/dev/null 2>&1 || { echo "snakemake not installed: skipped"; exit 77; }
/usr/bin/python3 -c "import h5py, matplotlib" 2>/dev/null || { echo "h5py/matplotlib missing: skipped"; exit 77; }
tmp=$(mktemp -d "${TMPDIR:-/tmp}/epivae-$tag.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
