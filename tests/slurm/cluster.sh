#!/usr/bin/env bash
# A private single-node Slurm cluster for the slurm executor's tests: munged
# with its own key and socket, slurmctld and slurmd started directly (no
# systemd) with a slurm.conf of their own, everything under DIR, on free
# ports, so it neither needs nor touches a system-wide Slurm or munge.
#
#   cluster.sh up DIR [--hide PATH]
#                         start it; prints `export SLURM_CONF=DIR/slurm.conf`
#                         (eval it, or pass SLURM_CONF to the commands).
#                         --hide: the node sees an empty tmpfs at PATH (slurmd
#                         in its own mount namespace), like a node that does
#                         not share that directory
#   cluster.sh down DIR   stop whatever of it runs (safe to call twice, or
#                         after a failed `up`)
#   cluster.sh status DIR exit 0 when the controller answers
#
# Callers tear down with a trap, so a failing test leaves nothing running:
#   trap 'tests/slurm/cluster.sh down "$dir"' EXIT
# No slurmdbd: there is no sacct; job states come from squeue and scontrol
# (MinJobAge keeps finished jobs listed for an hour).
set -euo pipefail

usage() { echo "usage: cluster.sh up|down|status DIR [--hide PATH]" >&2; exit 2; }
[ $# -eq 2 ] || { [ $# -eq 4 ] && [ "$1" = up ] && [ "$3" = --hide ]; } || usage
action="$1"
dir="$2"
hide="${4:-}"

# A TCP port nobody listens on (bash's /dev/tcp: a refused connection),
# below the kernel's ephemeral range: a port there can be the local end of
# another test's outgoing connection, which refuses a connect but not a bind.
free_port() {
  local p low
  low="$(cut -f1 /proc/sys/net/ipv4/ip_local_port_range 2>/dev/null || echo 32768)"
  [ "$low" -gt 12000 ] || low=32768
  for _ in $(seq 200); do
    p=$((10000 + RANDOM % (low - 10000)))
    if ! (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null; then echo "$p"; return 0; fi
  done
  echo "cluster.sh: no free port found" >&2
  return 1
}

# True when PID runs and is not a zombie (a daemon killed with -9 can linger
# as one that still answers kill -0).
alive() {
  local pid="$1"
  [ -n "$pid" ] && [ -r "/proc/$pid/status" ] && ! grep -q '^State:.*Z' "/proc/$pid/status"
}

pid_of() { [ -s "$1" ] && cat "$1" || true; }

require() {
  local missing=()
  for c in munged slurmctld slurmd sbatch squeue scontrol scancel; do
    command -v "$c" >/dev/null || missing+=("$c")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "cluster.sh: missing ${missing[*]}: install slurmctld slurmd slurm-client munge (scripts/setup.sh)" >&2
    exit 3
  fi
}

write_conf() {
  local ctld_port="$1" slurmd_port="$2"
  cat >"$dir/slurm.conf" <<EOF
# Written by tests/slurm/cluster.sh: a private single-node cluster.
ClusterName=revolvec-test
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=$(id -un)
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
DefMemPerCPU=256
SchedulerType=sched/builtin
SchedulerParameters=batch_sched_delay=0,sched_interval=2
SlurmdParameters=config_overrides
MpiDefault=none
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
ReturnToService=2
MinJobAge=3600
KillWait=2
InactiveLimit=0
OverTimeLimit=0
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
NodeName=localhost NodeAddr=127.0.0.1 CPUs=2 RealMemory=4096 State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
}

start_munge() {
  mkdir -p "$dir/munge" "$dir/munge-etc"
  chmod 0755 "$dir/munge"      # clients must reach the socket
  chmod 0700 "$dir/munge-etc"  # munged refuses a key others can read
  head -c 1024 /dev/urandom >"$dir/munge-etc/munge.key"
  chmod 0400 "$dir/munge-etc/munge.key"
  munged --force --key-file="$dir/munge-etc/munge.key" --socket="$dir/munge/munge.socket" \
    --pid-file="$dir/munge-etc/munged.pid" --log-file="$dir/log/munged.log" \
    --seed-file="$dir/munge-etc/munged.seed"
}

wait_for() {  # wait_for SECONDS COMMAND...
  local deadline=$((SECONDS + $1)); shift
  until "$@" >/dev/null 2>&1; do
    [ $SECONDS -lt $deadline ] || return 1
    sleep 0.2
  done
}

node_idle() { scontrol show node localhost 2>/dev/null | grep -Eq 'State=(IDLE|MIXED|ALLOCATED)'; }

fail_up() {
  echo "cluster.sh: $1; logs in $dir/log:" >&2
  tail -n 15 "$dir"/log/*.log >&2 2>/dev/null || true
  down
  exit 1
}

up() {
  require
  if [ -s "$dir/slurm.conf" ] && alive "$(pid_of "$dir/slurmctld.pid")"; then
    echo "cluster.sh: a cluster runs in $dir already (cluster.sh down $dir)" >&2
    exit 1
  fi
  rm -rf "$dir"
  mkdir -p "$dir/state" "$dir/spool" "$dir/log"
  chmod 0755 "$dir"
  write_conf "$(free_port)" "$(free_port)"
  export SLURM_CONF="$dir/slurm.conf"
  start_munge || fail_up "munged did not start"
  slurmctld -c -i -f "$SLURM_CONF" || fail_up "slurmctld did not start"
  wait_for 20 scontrol ping || fail_up "slurmctld does not answer"
  if [ -n "$hide" ]; then
    mkdir -p "$hide"
    unshare --mount --propagation private sh -c 'mount -t tmpfs none "$1" && exec slurmd -N localhost -f "$2"' \
      sh "$hide" "$SLURM_CONF" || fail_up "slurmd did not start (with $hide hidden)"
  else
    slurmd -N localhost -f "$SLURM_CONF" || fail_up "slurmd did not start"
  fi
  wait_for 30 node_idle || fail_up "the node did not come up"
  echo "export SLURM_CONF=$dir/slurm.conf"
}

stop_pid() {  # stop_pid PIDFILE NAME: TERM, then KILL after 5 s
  local pid; pid="$(pid_of "$1")"
  alive "$pid" || return 0
  kill -TERM "$pid" 2>/dev/null || true
  for _ in $(seq 50); do alive "$pid" || return 0; sleep 0.1; done
  echo "cluster.sh: $2 ($pid) ignored SIGTERM; killing it" >&2
  kill -KILL "$pid" 2>/dev/null || true
}

down() {
  [ -d "$dir" ] || return 0
  if [ -s "$dir/slurm.conf" ] && alive "$(pid_of "$dir/slurmctld.pid")"; then
    SLURM_CONF="$dir/slurm.conf" scancel --quiet --user="$(id -un)" 2>/dev/null || true
  fi
  stop_pid "$dir/slurmd.pid" slurmd
  stop_pid "$dir/slurmctld.pid" slurmctld
  stop_pid "$dir/munge-etc/munged.pid" munged
}

status() {
  SLURM_CONF="$dir/slurm.conf" scontrol ping >/dev/null 2>&1
}

case "$action" in
  up) dir="$(mkdir -p "$dir" && cd "$dir" && pwd)"; up ;;
  down) down ;;
  status) status ;;
  *) usage ;;
esac
