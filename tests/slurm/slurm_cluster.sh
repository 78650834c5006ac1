#!/usr/bin/env bash
# A throw-away one-node Slurm cluster for the tests, started without systemd:
#   slurm_cluster.sh start DIR   munged, slurmctld and slurmd with their own key, socket, ports,
#                                state and logs under DIR; waits until `sinfo` shows the node
#                                idle; writes DIR/env (export SLURM_CONF=...) and prints it.
#   slurm_cluster.sh stop DIR    stops what `start DIR` started (by the pids in DIR/*.pid).
# Several clusters can run at once (each has its own free ports and directories), so tests
# under `ctest -j2` each start their own. Needs root (or a user that may run the daemons) and
# the Debian packages slurm-wlm and munge (scripts/install-deps.sh).
set -euo pipefail

usage() { echo "usage: $0 start|stop DIR" >&2; exit 2; }
[ $# -eq 2 ] || usage
cmd=$1
dir=$(realpath -m "$2")

stop_cluster() {
  local name pid
  for name in slurmd slurmctld munged; do
    [ -f "$dir/$name.pid" ] || continue
    pid=$(cat "$dir/$name.pid")
    if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then
      kill -TERM "$pid" 2>/dev/null || true
      for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      kill -KILL "$pid" 2>/dev/null || true
    fi
    rm -f "$dir/$name.pid"
  done
}

free_port() {
  python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

fail() {
  echo "slurm_cluster: $*" >&2
  for log in munged.log slurmctld.log slurmd.log; do
    [ -f "$dir/$log" ] && { echo "--- $dir/$log (last lines)" >&2; tail -n 20 "$dir/$log" >&2; }
  done
  stop_cluster
  exit 1
}

start_cluster() {
  # slurmd makes Unix sockets SPOOL/localhost_JOB.STEP (at most 108 bytes in all).
  [ ${#dir} -le 60 ] || fail "directory path $dir is too long for slurmd's sockets (use at most 60 characters)"
  for exe in munged mungekey slurmctld slurmd sinfo; do
    command -v "$exe" >/dev/null || PATH=$PATH:/usr/sbin
    command -v "$exe" >/dev/null || fail "$exe not found (install slurm-wlm and munge: scripts/install-deps.sh)"
  done
  mkdir -p "$dir/state" "$dir/spool" "$dir/munge"
  chmod 700 "$dir/munge"
  mungekey --create --keyfile="$dir/munge/munge.key" --force >/dev/null 2>&1 ||
    dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
  chmod 600 "$dir/munge/munge.key"
  local socket="$dir/munge/munge.socket"
  munged --force --socket="$socket" --key-file="$dir/munge/munge.key" \
    --pid-file="$dir/munged.pid" --log-file="$dir/munged.log" --seed-file="$dir/munge/seed" \
    || fail "munged did not start"
  for _ in $(seq 50); do [ -S "$socket" ] && break; sleep 0.1; done
  [ -S "$socket" ] || fail "munged made no socket at $socket"

  local ctld_port slurmd_port user
  ctld_port=$(free_port)
  slurmd_port=$(free_port)
  while [ "$slurmd_port" = "$ctld_port" ]; do slurmd_port=$(free_port); done
  user=$(id -un)
  cat >"$dir/slurm.conf" <<CONF
ClusterName=mcbtest$(basename "$dir" | tr -cd 'a-z0-9' | tail -c 20)
SlurmctldHost=localhost
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=$user
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/pgid
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$dir/jobcomp.txt
MpiDefault=none
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
MinJobAge=300
KillWait=2
SchedulerType=sched/backfill
SchedulerParameters=sched_interval=1
MaxArraySize=10001
NodeName=localhost NodeAddr=127.0.0.1 CPUs=2 RealMemory=1000 State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
CONF
  export SLURM_CONF="$dir/slurm.conf"
  printf 'export SLURM_CONF=%q\n' "$SLURM_CONF" >"$dir/env"
  setsid slurmctld -D -f "$SLURM_CONF" >"$dir/slurmctld.out" 2>&1 </dev/null &
  echo $! >"$dir/slurmctld.pid.launch"
  setsid slurmd -D -N localhost -f "$SLURM_CONF" >"$dir/slurmd.out" 2>&1 </dev/null &
  echo $! >"$dir/slurmd.pid.launch"
  # The daemons write their own pid files; until they do, the launch pids stand in.
  cp "$dir/slurmctld.pid.launch" "$dir/slurmctld.pid"
  cp "$dir/slurmd.pid.launch" "$dir/slurmd.pid"
  local state=""
  for _ in $(seq 300); do
    state=$(sinfo -h -N -o '%T' 2>/dev/null | head -n1 || true)
    [ "$state" = "idle" ] && break
    kill -0 "$(cat "$dir/slurmctld.pid.launch")" 2>/dev/null || fail "slurmctld exited"
    kill -0 "$(cat "$dir/slurmd.pid.launch")" 2>/dev/null || fail "slurmd exited"
    sleep 0.1
  done
  [ "$state" = "idle" ] || fail "node not idle after 30 s (sinfo says '${state}')"
  cat "$dir/env"
}

case $cmd in
  start) trap 'fail "interrupted"' INT TERM; start_cluster ;;
  stop) stop_cluster ;;
  *) usage ;;
esac
