#!/usr/bin/env bash
# A throwaway one-node Slurm cluster on this Debian 12 machine, and the workflow through it.
#
#   sudo workflow/slurm/test-one-node.sh          # as root; about 10 minutes on 2 cores
#
# 1. installs what is missing of slurm-wlm, munge, slurmdbd, mariadb-server (apt-get; no daemon
#    is started by the packages, none is enabled);
# 2. writes, under a fresh temporary directory, a slurm.conf for this host (its short hostname,
#    nproc CPUs, ~90 % of the memory free(1) reports), a munge key, a MariaDB data directory and
#    a slurmdbd.conf, and starts munged, mariadbd, slurmdbd, slurmctld and slurmd directly (no
#    systemd), each listening on 127.0.0.1 or on a free port of this host only;
# 3. runs the configuration (default workflow/config/quick.yaml) through the Slurm profile
#    (default workflow/profiles/slurm) with results/figures in TMP/slurm/, checks with sacct that
#    every job Snakemake submitted went through sbatch and COMPLETED, then runs it locally with
#    --cores 2 into TMP/local/, and compares the two values.md (the date line and the two
#    results paths ignored);
# 4. on exit (also on failure or a signal) cancels its jobs and stops every daemon it started.
#
# The last line is "slurm S s, local L s, values identical: yes|no" (exit 0 only for yes).
# Environment: EPIVAE_BUILD (build folder, default <repo>/build), EPIVAE_SLURM_CONFIG,
# EPIVAE_SLURM_PROFILE (another profile, to compare), EPIVAE_SLURM_KEEP=1 (keep the temporary
# directory; it is kept anyway after a failure), TMPDIR. The daemons' state, logs and both runs'
# outputs are in the temporary directory; nothing under /etc is changed, so a second run (or one
# beside a real Slurm/MariaDB of the host: other sockets, other ports) works the same.
set -euo pipefail

REPO=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=${EPIVAE_BUILD:-$REPO/build}
CONFIG=${EPIVAE_SLURM_CONFIG:-$REPO/workflow/config/quick.yaml}
PROFILE=${EPIVAE_SLURM_PROFILE:-$REPO/workflow/profiles/slurm}
SNAKEFILE=$REPO/workflow/Snakefile
CLUSTER=epivae-test

say() { echo "== $*"; }
die() { echo "FAIL: $*"; exit 1; }

[ "$(id -u)" = 0 ] || die "run as root (it installs packages and starts daemons)"
[ -x "$BUILD/relax3d/epivae-relax3d" ] || die "no tools in $BUILD (meson setup build && ninja -C build)"
command -v snakemake >/dev/null 2>&1 || die "snakemake not installed"
# Snakemake 7.21's Slurm executor reads $USER and stops with a KeyError where it is unset (CI, a
# container, cron); the Snakefile sets it too
export USER=${USER:-$(id -un)}

# ---------------------------------------------------------------- state, cleanup
T=$(mktemp -d "${TMPDIR:-/tmp}/epivae-slurm.XXXXXX")
chmod 700 "$T"
mkdir -p "$T/etc" "$T/log" "$T/munge" "$T/ctld" "$T/spool" "$T/slurm" "$T/local"
declare -A PID=()  # daemon -> pid (our children, started in the foreground mode)
ORDER=()           # start order; stopped in reverse
SNAKE=""           # the running snakemake, if any
MADE_POLICY=0      # we created /usr/sbin/policy-rc.d for the installation

stop_pid() { # pid name: TERM, then KILL after 30 s
  local p=$1 i
  kill -0 "$p" 2>/dev/null || return 0
  kill -TERM "$p" 2>/dev/null || return 0
  for i in $(seq 1 60); do kill -0 "$p" 2>/dev/null || break; sleep 0.5; done
  if kill -0 "$p" 2>/dev/null; then echo "$2 ($p) did not stop: killed" >&2; kill -KILL "$p" 2>/dev/null; fi
  wait "$p" 2>/dev/null || true
}

cleanup() {
  local rc=$? i d
  set +e
  trap - EXIT INT TERM
  [ -n "$SNAKE" ] && stop_pid "$SNAKE" snakemake
  if [ -n "${PID[slurmctld]:-}" ] && kill -0 "${PID[slurmctld]}" 2>/dev/null; then
    scancel --quiet --user=root >/dev/null 2>&1          # this cluster's jobs only
    for i in $(seq 1 20); do [ -z "$(squeue -h -o %i 2>/dev/null)" ] && break; sleep 1; done
  fi
  for ((i = ${#ORDER[@]} - 1; i >= 0; i--)); do d=${ORDER[i]}; stop_pid "${PID[$d]}" "$d"; done
  [ "$MADE_POLICY" = 1 ] && rm -f /usr/sbin/policy-rc.d
  if [ "$rc" -eq 0 ] && [ "${EPIVAE_SLURM_KEEP:-0}" != 1 ]; then
    rm -rf "$T"
  else
    echo "(kept $T: daemon logs in log/, the runs in slurm/ and local/)" >&2
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

start() { # name command...: start a daemon in the foreground mode, as our child
  local name=$1; shift
  "$@" > "$T/log/$name.out" 2>&1 &
  PID[$name]=$!
  ORDER+=("$name")
}

wait_for() { # seconds what command...: retry until the command succeeds
  local n=$1 what=$2 end=$((SECONDS + $1)); shift 2
  while [ "$SECONDS" -lt "$end" ]; do timeout 20 "$@" >/dev/null 2>&1 && return 0; sleep 1; done
  echo "--- logs:"; tail -n 20 "$T"/log/* 2>/dev/null
  die "$what not up after $n s"
}

# ---------------------------------------------------------------- packages
need=()
for p in slurm-wlm munge slurmdbd mariadb-server; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need+=("$p")
done
if [ ${#need[@]} -gt 0 ]; then
  say "installing ${need[*]}"
  if [ ! -e /usr/sbin/policy-rc.d ]; then # keep the packages from starting their daemons
    printf '#!/bin/sh\nexit 101\n' > /usr/sbin/policy-rc.d && chmod 755 /usr/sbin/policy-rc.d
    MADE_POLICY=1
  fi
  apt-get update -qq >/dev/null
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${need[@]}" \
    > "$T/log/apt.log" 2>&1 || { tail -n 20 "$T/log/apt.log"; die "apt-get install failed"; }
  [ "$MADE_POLICY" = 1 ] && rm -f /usr/sbin/policy-rc.d && MADE_POLICY=0
fi

# ---------------------------------------------------------------- configuration
NODE=$(hostname -s)
CPUS=$(nproc)
MEM=$(free -m | awk '/^Mem:/ {print int($2 * 0.9)}')
read -r P_CTLD P_SLURMD P_DBD P_SQL < <(/usr/bin/python3 -c '
import socket
s = [socket.socket() for _ in range(4)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
DBPASS=$(od -An -N12 -tx1 /dev/urandom | tr -d ' \n')
SQLSOCK=$T/mysql.sock
MUNGESOCK=$T/munge/munge.socket.2
export SLURM_CONF=$T/etc/slurm.conf   # every Slurm command and daemon, and the jobs (--export=ALL)

cat > "$SLURM_CONF" <<EOF
# generated by workflow/slurm/test-one-node.sh: one node, this host only
ClusterName=$CLUSTER
SlurmctldHost=$NODE(127.0.0.1)
SlurmctldPort=$P_CTLD
SlurmdPort=$P_SLURMD
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$MUNGESOCK
StateSaveLocation=$T/ctld
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/log/slurmctld.log
SlurmdLogFile=$T/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU_Memory
ReturnToService=2
AccountingStorageType=accounting_storage/slurmdbd
AccountingStorageHost=127.0.0.1
AccountingStoragePort=$P_DBD
AccountingStoragePass=$MUNGESOCK
JobCompType=jobcomp/none
NodeName=$NODE NodeAddr=127.0.0.1 NodeHostname=$NODE CPUs=$CPUS RealMemory=$MEM State=UNKNOWN
PartitionName=debug Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
EOF
cat > "$T/etc/slurmdbd.conf" <<EOF
AuthType=auth/munge
AuthInfo=socket=$MUNGESOCK
DbdHost=localhost
DbdAddr=127.0.0.1
DbdPort=$P_DBD
SlurmUser=root
PidFile=$T/slurmdbd.pid
LogFile=$T/log/slurmdbd.log
StorageType=accounting_storage/mysql
StorageHost=127.0.0.1
StoragePort=$P_SQL
StorageUser=slurm
StoragePass=$DBPASS
StorageLoc=slurm_acct_db
EOF
chmod 600 "$T/etc/slurmdbd.conf"

# ---------------------------------------------------------------- daemons
say "munged"
dd if=/dev/urandom of="$T/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$T/munge/munge.key"
start munged munged --foreground --force --key-file="$T/munge/munge.key" --socket="$MUNGESOCK" \
  --pid-file="$T/munge/munged.pid" --log-file="$T/log/munged.log" --seed-file="$T/munge/munged.seed"
wait_for 20 munged sh -c "munge -S '$MUNGESOCK' -n | unmunge -S '$MUNGESOCK'"

say "mariadbd (127.0.0.1:$P_SQL)"
mariadb-install-db --no-defaults --datadir="$T/mysql" --user=root --skip-test-db \
  --auth-root-authentication-method=socket > "$T/log/mariadb-install.log" 2>&1 \
  || { tail -n 20 "$T/log/mariadb-install.log"; die "mariadb-install-db failed"; }
start mariadbd mariadbd --no-defaults --datadir="$T/mysql" --socket="$SQLSOCK" --port="$P_SQL" \
  --bind-address=127.0.0.1 --skip-name-resolve --user=root --pid-file="$T/mariadbd.pid" \
  --log-error="$T/log/mariadbd.log" --innodb-lock-wait-timeout=900 --innodb-buffer-pool-size=1024M
wait_for 60 mariadbd mariadb-admin --no-defaults -S "$SQLSOCK" -u root ping
mariadb --no-defaults -S "$SQLSOCK" -u root <<EOF
CREATE USER 'slurm'@'127.0.0.1' IDENTIFIED BY '$DBPASS';
GRANT ALL ON slurm_acct_db.* TO 'slurm'@'127.0.0.1';
EOF

say "slurmdbd (127.0.0.1:$P_DBD)"
start slurmdbd slurmdbd -D
wait_for 60 slurmdbd sacctmgr -n list cluster
sacctmgr -i -Q add cluster "$CLUSTER" >/dev/null
sacctmgr -i -Q add account epivae Cluster="$CLUSTER" Description=test Organization=test >/dev/null
sacctmgr -i -Q add user root Account=epivae Cluster="$CLUSTER" >/dev/null 2>&1 || true

say "slurmctld (port $P_CTLD), slurmd (port $P_SLURMD): node $NODE, $CPUS CPUs, $MEM MB"
start slurmctld slurmctld -D -i
wait_for 60 slurmctld scontrol ping
start slurmd slurmd -D -N "$NODE"
wait_for 60 "slurmd (node idle)" sh -c "sinfo -h -n '$NODE' -o %T | grep -qx idle"
timeout 120 srun -N1 -n1 true || die "srun true failed on the new cluster"

# ---------------------------------------------------------------- the two runs
snake() { # dir log args...: snakemake in dir (its own .snakemake/), results and figures there
  local dir=$1 log=$2; shift 2
  (cd "$dir" && exec snakemake -s "$SNAKEFILE" --configfile "$CONFIG" \
     --config bin="$BUILD" results="$dir/results" figures="$dir/figures" "$@") > "$log" 2>&1 &
  SNAKE=$!
  local rc=0
  wait "$SNAKE" || rc=$?
  SNAKE=""
  return "$rc"
}

say "workflow through Slurm ($PROFILE)"
t0=$(date +%s)
snake "$T/slurm" "$T/slurm/snakemake.log" --profile "$PROFILE" \
  || { tail -n 40 "$T/slurm/snakemake.log"; die "the Slurm run failed"; }
S=$(($(date +%s) - t0))

# every submitted job is in the accounting database, COMPLETED
grep -o "submitted with SLURM jobid [0-9]*" "$T/slurm/snakemake.log" | awk '{print $NF}' | sort -u > "$T/slurm/submitted"
sacct -n -X -P -a -S 2000-01-01 -o JobIDRaw,JobName,State > "$T/slurm/sacct"
n_sub=$(wc -l < "$T/slurm/submitted")
n_done=$(awk -F'|' '$2 ~ /^snakejob_/ && $3 == "COMPLETED" {print $1}' "$T/slurm/sacct" | sort -u \
         | comm -12 - "$T/slurm/submitted" | wc -l)
[ "$n_sub" -gt 0 ] && [ "$n_done" -eq "$n_sub" ] \
  || { cat "$T/slurm/sacct"; die "$n_sub jobs submitted, $n_done of them COMPLETED in sacct"; }
say "$n_sub jobs through sbatch, all COMPLETED in sacct ($S s)"

say "workflow locally (--cores 2)"
t0=$(date +%s)
snake "$T/local" "$T/local/snakemake.log" --cores 2 \
  || { tail -n 40 "$T/local/snakemake.log"; die "the local run failed"; }
L=$(($(date +%s) - t0))

norm() { # values.md without its date line, the run's own folder spelled RUN
  sed -e "s#$2#RUN#g" "$1" | grep -Ev '[0-9]{4}-[0-9]{2}-[0-9]{2}'
}
for r in slurm local; do
  [ -s "$T/$r/figures/values.md" ] || die "$r run: no values.md"
  norm "$T/$r/figures/values.md" "$T/$r" > "$T/$r/values.norm"
done
same=no
cmp -s "$T/slurm/values.norm" "$T/local/values.norm" && same=yes
[ "$same" = yes ] || diff "$T/slurm/values.norm" "$T/local/values.norm" | head -n 20
echo "slurm $S s, local $L s, values identical: $same"
[ "$same" = yes ]
