#!/usr/bin/env bash
# Re-records the squeue and scontrol outputs in this folder from a private
# test cluster (tests/slurm/cluster.sh): one array whose tasks complete,
# fail with exit 3, die by SIGKILL, get cancelled while running, get
# cancelled while pending (they vanish), run past a one-minute limit, run on
# a node that goes down (--no-requeue: NODE_FAIL), and stay running or
# pending. Takes about 90 s (Slurm enforces limits every 30 s).
#   tests/data/slurm/record.sh [OUTDIR]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
out="${1:-$here}"
tmp="$(mktemp -d /tmp/revolvec-slurm-record.XXXXXX)"
trap '"$here/../../slurm/cluster.sh" down "$tmp/cluster"; rm -rf "$tmp"' EXIT
trap 'exit 1' INT TERM
eval "$("$here/../../slurm/cluster.sh" up "$tmp/cluster")"
fields='JobArrayID:|,ArrayJobID:|,ArrayTaskID:|,State:|,Reason:|,exit_code:|,NodeList:|'
n=$(sbatch --parsable --no-requeue --array=0-1 --output=/dev/null --wrap="sleep 100")
until squeue -h -j "$n" -t running -r | grep -q .; do sleep 0.5; done
scontrol update nodename=localhost state=down reason=revolvec-record
sleep 3
squeue -t all -r -h -j "$n" -O "$fields" >"$out/squeue_node_fail.txt"
scontrol update nodename=localhost state=resume 2>/dev/null || true
scancel "$n"
until sinfo -h -o %t | grep -q idle; do sleep 0.5; done
cat >"$tmp/task.sh" <<'SH'
#!/bin/bash
case "$SLURM_ARRAY_TASK_ID" in
  0) exit 0 ;;
  1) exit 3 ;;
  2) kill -9 $$ ;;
  *) sleep 300 ;;
esac
SH
a=$(sbatch --parsable --array=0-7 --time=1 --mem=100M --output=/dev/null "$tmp/task.sh")
until squeue -h -j "$a" -t running -r | grep -q "^ *${a}_3 "; do sleep 0.5; done
scancel "${a}_3"    # cancelled while running
scancel "${a}_7"    # cancelled while pending: it vanishes
sleep 3
squeue -t all -r -h -j "$a" -O "$fields" >"$out/squeue_mixed.txt"
scontrol show job -o "$a" >"$out/scontrol_mixed.txt"
until squeue -h -j "$a" -t all -r -O "State:|" | grep -q TIMEOUT; do sleep 2; done
squeue -t all -r -h -j "$a" -O "$fields" >"$out/squeue_timeout.txt"
scontrol show job -o "$a" >"$out/scontrol_timeout.txt"
set +e
squeue -t all -r -h -j 999999 -O "$fields" >"$out/squeue_unknown_job.txt" 2>"$out/squeue_unknown_job.stderr"
echo "$?" >"$out/squeue_unknown_job.status"
scontrol show job -o 999999 >"$out/scontrol_unknown_job.txt" 2>&1
echo "recorded into $out"
