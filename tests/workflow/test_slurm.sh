#!/bin/sh
# The workflow through a throwaway one-node Slurm: runs workflow/slurm/test-one-node.sh (installs
# and starts munge, MariaDB + slurmdbd, slurmctld, slurmd; the quick configuration through
# workflow/profiles/slurm and locally; values.md compared). Root, about 10 minutes: only with
# EPIVAE_SLURM_TEST=1, never in normal CI. Environment: EPIVAE_BUILD, EPIVAE_SOURCE. Exit 77 = skipped.
set -eu
SRC=${EPIVAE_SOURCE:?EPIVAE_SOURCE not set}
[ "${EPIVAE_SLURM_TEST:-0}" = 1 ] || { echo "EPIVAE_SLURM_TEST=1 not set (one-node Slurm as root, ~10 min): skipped"; exit 77; }
[ "$(id -u)" = 0 ] || { echo "not root (it installs and starts the Slurm daemons): skipped"; exit 77; }
exec bash "$SRC/workflow/slurm/test-one-node.sh"
