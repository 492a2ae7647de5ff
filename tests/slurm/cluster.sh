#!/usr/bin/env bash
# A one-node Slurm cluster on this machine for the tests: munged, slurmctld and slurmd on
# localhost, every file (configuration, key, state, logs) in DIR, run as the calling user, on
# ports picked at random so clusters of other build trees can run beside it. The sockets (the
# spool and munge's) live in a short folder under /tmp that DIR/runtime names: a Unix socket
# path holds at most 108 bytes, which a deep build tree's DIR exceeds.
#   tests/slurm/cluster.sh start DIR   writes DIR/slurm.conf, starts the daemons, waits for the node
#   tests/slurm/cluster.sh stop DIR    stops the daemons DIR's pid files name
# Without Slurm or munge installed, `start` writes DIR/skip with the reason and exits 0: the
# test reads it and skips (scripts/install-deps.sh --test installs them).
set -euo pipefail
what=${1:-}
dir=${2:-}
[ -n "$dir" ] || { echo "usage: $0 start|stop DIR" >&2; exit 2; }

stop() {
  # All at once, then wait for each: the daemons' shut-downs overlap.
  local pids=()
  for name in slurmd slurmctld munged; do
    [ -f "$dir/$name.pid" ] || continue
    pid=$(cat "$dir/$name.pid")
    kill "$pid" 2>/dev/null && pids+=("$pid")
    rm -f "$dir/$name.pid"
  done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  done
  if [ -f "$dir/runtime" ]; then
    rm -rf "$(cat "$dir/runtime")"
    rm -f "$dir/runtime"
  fi
}

start() {
  [ ! -f "$dir/runtime" ] || rm -rf "$(cat "$dir/runtime")"
  rm -rf "$dir"
  mkdir -p "$dir/state" "$dir/munge"
  chmod 700 "$dir/munge"
  runtime=$(mktemp -d /tmp/purkinje-slurm.XXXXXX)
  echo "$runtime" > "$dir/runtime"
  mkdir -p "$runtime/spool" "$runtime/munge"
  chmod 700 "$runtime/munge"
  for p in munged slurmctld slurmd sbatch squeue scancel sinfo; do
    if ! command -v "$p" >/dev/null 2>&1 && [ ! -x "/usr/sbin/$p" ]; then
      echo "Slurm is not installed ($p missing: scripts/install-deps.sh --test installs slurmctld, slurmd, slurm-client, munge)" > "$dir/skip"
      cat "$dir/skip"
      exit 0
    fi
  done
  export PATH="$PATH:/usr/sbin"
  user=$(id -un)
  host=$(hostname -s)
  # The memory a stage may ask for (sbatch --mem): half the machine's, below what slurmd finds.
  memory_mib=$(( $(awk '/^MemTotal:/ {print $2}' /proc/meminfo) / 2048 ))
  port=$((20000 + RANDOM % 20000))
  dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
  chmod 600 "$dir/munge/munge.key"
  munged --force --socket="$runtime/munge/munge.socket" --key-file="$dir/munge/munge.key" \
    --log-file="$dir/munge/munged.log" --pid-file="$dir/munged.pid" --seed-file="$dir/munge/munged.seed"
  cat > "$dir/slurm.conf" <<CONF
ClusterName=purkinje-test
SlurmctldHost=$host(127.0.0.1)
SlurmUser=$user
SlurmdUser=$user
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$runtime/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$runtime/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
NodeName=purkinje-node NodeAddr=127.0.0.1 NodeHostname=$host CPUs=2 RealMemory=$memory_mib State=UNKNOWN
PartitionName=test Nodes=purkinje-node Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF="$dir/slurm.conf"
  slurmctld -c -f "$SLURM_CONF"
  slurmd -f "$SLURM_CONF" -N purkinje-node
  for _ in $(seq 100); do
    state=$(sinfo -h -N -o %T 2>/dev/null || true)
    case "$state" in idle*|mixed*|allocated*) echo "cluster: node $state, SLURM_CONF=$SLURM_CONF"; return 0 ;; esac
    sleep 0.2
  done
  echo "cluster: the node did not come up (state '${state:-none}'); logs in $dir" >&2
  tail -5 "$dir/slurmctld.log" "$dir/slurmd.log" >&2 || true
  stop
  exit 1
}

case "$what" in
  start) start ;;
  stop) stop ;;
  *) echo "usage: $0 start|stop DIR" >&2; exit 2 ;;
esac
