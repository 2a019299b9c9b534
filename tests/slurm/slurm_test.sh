#!/usr/bin/env bash
# The slurm executor on a real single-node cluster (cluster.sh), one case per
# ctest test so they run side by side, each on its own cluster:
#   evolve    a small evolution with real `revolvec train` trainings; equals
#             the same run on the local executor
#   failures  a training that exits non-zero (retried, fails again), one
#             that fails once (retried, trains), a running task cancelled
#             with scancel (fails; its retry trains), a pending task
#             cancelled (vanishes: resubmitted, not counted as a failure)
#   timeout   a task past its Slurm time limit (one minute, Slurm's
#             smallest; enforced within about 30 s after that)
#   misconfigured
#             a partition sbatch rejects (the probe, then the array, say
#             so); a node that does not see the run directory (cluster.sh
#             --hide): the probe stops the run with a clear message; without
#             the probe every training fails saying why
#   resume    the evolution killed with -9 while an array runs, resumed: it
#             reattaches (no second submission; also when only the array's
#             name was recorded) and ends like a run that was never
#             interrupted
# Usage: slurm_test.sh CASE REVOLVEC FAKE_TRAINER TMPDIR
# Exits 77 (skipped) without the Slurm packages or root (misconfigured: or
# without mount namespaces).
set -euo pipefail
case_="$1" rv="$2" fake="$3" tmp="$4"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
for c in munged slurmctld slurmd sbatch; do
  command -v "$c" >/dev/null || { echo "SKIP: $c missing (scripts/setup.sh installs Slurm)"; exit 77; }
done
[ "$(id -u)" -eq 0 ] || { echo "SKIP: slurmd needs root"; exit 77; }
if [ "$case_" = misconfigured ]; then
  probe_dir="$(mktemp -d)"
  if ! unshare --mount --propagation private sh -c 'mount -t tmpfs none "$1"' sh "$probe_dir" 2>/dev/null; then
    rmdir "$probe_dir"
    echo "SKIP: no mount namespaces here (unshare --mount)"
    exit 77
  fi
  rmdir "$probe_dir"
fi

rm -rf "$tmp"
mkdir -p "$tmp"
evolve_pid=""
cluster="$(mktemp -d /tmp/revolvec-slurm.XXXXXX)"  # short: munge's socket path has a length limit
cleanup() {
  [ -z "$evolve_pid" ] || kill -9 "$evolve_pid" 2>/dev/null || true
  "$here/cluster.sh" down "$cluster"
  rm -rf "$cluster"
}
trap cleanup EXIT
trap 'exit 1' INT TERM
hide=()  # misconfigured: the node sees an empty directory at $tmp/hidden
[ "$case_" != misconfigured ] || hide=(--hide "$tmp/hidden")
eval "$("$here/cluster.sh" up "$cluster" "${hide[@]}")"

fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
wait_until() {  # wait_until SECONDS COMMAND...
  local deadline=$((SECONDS + $1)); shift
  until "$@"; do
    [ $SECONDS -lt $deadline ] || return 1
    sleep 0.3
  done
}
# The Slurm task (JOBID_TASK) training individual $2 of run $1, attempt 1.
task_of() { cut -d' ' -f1 "$1/individuals/$2/train-1/slurm-job" 2>/dev/null; }
task_state() {
  squeue -h -r -t all -O "JobArrayID:|,State:|" | awk -F'|' -v t="$1" '$1 == t { print $2 }'
}
task_is() { local t; t="$(task_of "$1" "$2")" && [ -n "$t" ] && [ "$(task_state "$t")" = "$3" ]; }
# `runs show --json`: individual ID's FIELD.
field() {
  "$rv" runs show "$1" --json | /usr/bin/python3 -c \
    "import json,sys; d=json.load(sys.stdin); print([i for i in d['individuals'] if i['id']==$2][0]['$3'])"
}
expect_field() {  # expect_field RUN ID FIELD PATTERN
  local v; v="$(field "$1" "$2" "$3")"
  grep -q -- "$4" <<<"$v" || fail "individual $2: $3 is '${v:0:300}', expected /$4/"
}
# The messages of run $1's events of kind $2 for individual $3.
events() {
  /usr/bin/python3 -c "import sqlite3,sys; c=sqlite3.connect('file:$1/run.db?mode=ro', uri=True)
for (m,) in c.execute('SELECT message FROM events WHERE kind=? AND individual=?', ('$2', $3)): print(m)"
}
arrays() { ls "$1/slurm" | grep -c "^revolvec-$2-[0-9a-f]*\.sh$" || true; }
same_runs() {  # same_runs A B: equal `runs show` apart from the header line
  diff <("$rv" runs show "$1" | tail -n +2) <("$rv" runs show "$2" | tail -n +2) || fail "$1 and $2 differ"
}

slurm=(--plain --set executor.kind=slurm --set executor.poll_seconds=0.5)
behaviour="$tmp/behaviour"
touch "$behaviour"
fake_command="training.command=['$here/trainer.sh', '$behaviour', '{individual}', '{out}', '$fake', '{program}', \
'--env', '{env}', '--steps', '{steps}', '--seed', '{seed}', '--out', '{out}']"

case "$case_" in
evolve)
  small=(--set run.generations=2 --set run.individuals=3 --set training.steps=2000)
  "$rv" evolve examples/presets/quick.toml --run-dir "$tmp/slurm" "${small[@]}" "${slurm[@]}" >"$tmp/slurm.log" 2>&1 ||
    { fail "the slurm run exited $?"; cat "$tmp/slurm.log"; }
  grep -q "probe job ran on node" "$tmp/slurm.log" || fail "no probe line"
  grep -q "finished" "$tmp/slurm.log" || fail "the run did not finish"
  # one array per generation, and one for the final re-evaluation (the preset's 2 x 3 fresh seeds)
  [ "$(arrays "$tmp/slurm" quick)" = 3 ] || fail "expected 3 job arrays, found $(arrays "$tmp/slurm" quick)"
  [ "$(ls -d "$tmp"/slurm/individuals/*/final-*-1 | wc -l)" = 6 ] || fail "expected 6 final re-evaluation trainings"
  for f in "$tmp"/slurm/individuals/*/final-*-1; do
    [ "$(cat "$f/slurm-exit" 2>/dev/null)" = 0 ] || fail "$f: no exit file"
  done
  for i in 1 2 3 4 5 6; do
    expect_field "$tmp/slurm" "$i" status rated
    [ "$(cat "$tmp/slurm/individuals/$i/train-1/slurm-exit" 2>/dev/null)" = 0 ] || fail "individual $i: no exit file"
  done
  "$rv" evolve examples/presets/quick.toml --run-dir "$tmp/local" "${small[@]}" --plain >"$tmp/local.log" 2>&1 ||
    fail "the local run failed"
  same_runs "$tmp/slurm" "$tmp/local"
  ;;
failures)
  printf '1 sleep15\n2 fail\n3 hang1\n5 flaky\n' >"$behaviour"
  "$rv" evolve examples/presets/quick.toml --run-dir "$tmp/run" --set run.generations=1 --set run.individuals=5 \
    --set training.retries=1 --set "$fake_command" "${slurm[@]}" >"$tmp/run.log" 2>&1 &
  evolve_pid=$!
  # 2 CPUs: individual 1 sleeps, 2 fails at once, 3 hangs; 4 and 5 wait.
  wait_until 60 task_is "$tmp/run" 3 RUNNING || fail "individual 3 never ran"
  task_is "$tmp/run" 1 RUNNING || fail "individual 1 is not running"
  task_is "$tmp/run" 4 PENDING || fail "individual 4 is not pending"
  scancel "$(task_of "$tmp/run" 3)" "$(task_of "$tmp/run" 4)"
  wait "$evolve_pid" || fail "evolve exited $?"
  evolve_pid=""
  expect_field "$tmp/run" 1 status rated
  expect_field "$tmp/run" 2 status failed
  expect_field "$tmp/run" 2 error "exit status 3"
  expect_field "$tmp/run" 2 error "fails on purpose"
  expect_field "$tmp/run" 2 train_dir "train-2$"
  grep -q "was cancelled" <<<"$(events "$tmp/run" retry 3)" || fail "individual 3: no retry after a cancellation"
  grep -q "CANCELLED AT" "$tmp/run/individuals/3/train-1/train.log" || fail "individual 3: Slurm's note not in its log"
  expect_field "$tmp/run" 3 status rated
  expect_field "$tmp/run" 3 train_dir "train-2$"
  expect_field "$tmp/run" 4 status rated
  expect_field "$tmp/run" 4 train_dir "train-1$"
  grep -q "lost by the cluster; resubmitted" "$tmp/run/individuals/4/train-1/train.log" ||
    fail "individual 4 was not resubmitted"
  expect_field "$tmp/run" 5 status rated
  expect_field "$tmp/run" 5 train_dir "train-2$"
  [ $fails -eq 0 ] || cat "$tmp/run.log"
  ;;
timeout)
  printf '1 hang\n' >"$behaviour"
  "$rv" evolve examples/presets/quick.toml --run-dir "$tmp/run" --set run.generations=1 --set run.individuals=2 \
    --set executor.time_limit=1 --set "$fake_command" "${slurm[@]}" >"$tmp/run.log" 2>&1 || fail "evolve exited $?"
  expect_field "$tmp/run" 1 status failed
  expect_field "$tmp/run" 1 error "ran past its Slurm time limit"
  expect_field "$tmp/run" 1 error "DUE TO TIME LIMIT"
  expect_field "$tmp/run" 2 status rated
  ;;
resume)
  small=(--set run.generations=3 --set run.individuals=4 --set "$fake_command")
  export REVOLVEC_FAKE_SLEEP_MS=2500
  "$rv" evolve examples/presets/quick.toml --run-dir "$tmp/run" "${small[@]}" "${slurm[@]}" >"$tmp/run.log" 2>&1 &
  evolve_pid=$!
  wait_until 60 task_is "$tmp/run" 5 RUNNING || fail "generation 1 never ran"
  kill -9 "$evolve_pid"
  wait "$evolve_pid" 2>/dev/null || true
  evolve_pid=""
  task_is "$tmp/run" 5 RUNNING || fail "the array did not outlive the loop"
  # As if the kill came between sbatch's answer and the database update: no
  # handles, and slurm-job files that name the array but not its id.
  /usr/bin/python3 -c "import sqlite3; c=sqlite3.connect('$tmp/run/run.db')
c.execute(\"UPDATE individuals SET executor_handle='' WHERE generation=1\"); c.commit()"
  for i in 5 6 7 8; do
    read -r handle name <"$tmp/run/individuals/$i/train-1/slurm-job"
    echo "$name ${handle#*_}" >"$tmp/run/individuals/$i/train-1/slurm-job"
  done
  "$rv" evolve --resume "$tmp/run" --plain >"$tmp/resume.log" 2>&1 || { fail "resume exited $?"; cat "$tmp/resume.log"; }
  [ "$(arrays "$tmp/run" quick)" = 4 ] ||
    fail "expected 4 job arrays (one per generation and the final re-evaluation), found $(arrays "$tmp/run" quick)"
  for i in $(seq 12); do expect_field "$tmp/run" "$i" train_dir "train-1$"; done
  unset REVOLVEC_FAKE_SLEEP_MS
  "$rv" evolve examples/presets/quick.toml --run-dir "$tmp/local" "${small[@]}" --plain >"$tmp/local.log" 2>&1 ||
    fail "the local run failed"
  same_runs "$tmp/run" "$tmp/local"
  ;;
misconfigured)
  small=(--set run.generations=1 --set run.individuals=2 --set "$fake_command")
  out="$("$rv" evolve examples/presets/quick.toml --run-dir "$tmp/p1" "${small[@]}" "${slurm[@]}" \
    --set executor.partition=nosuch 2>&1)" && fail "evolve went on with a partition that does not exist"
  grep -q "sbatch rejected the probe job.*invalid partition.*check executor.partition" <<<"$out" ||
    fail "no clear message for a bad partition (probe): $out"
  out="$("$rv" evolve examples/presets/quick.toml --run-dir "$tmp/p2" "${small[@]}" "${slurm[@]}" \
    --set executor.partition=nosuch --set executor.probe=false 2>&1)" && fail "evolve went on with a bad partition"
  grep -q "sbatch rejected the job array: sbatch: error: invalid partition" <<<"$out" && grep -q "check executor.partition" \
    <<<"$out" || fail "no clear message for a bad partition (array): $out"
  run="$tmp/hidden/run"
  out="$("$rv" evolve examples/presets/quick.toml --run-dir "$run" "${small[@]}" "${slurm[@]}" 2>&1)" &&
    fail "evolve went on although the node cannot see the run directory"
  grep -q "filesystem every node mounts at the same path" <<<"$out" || fail "no clear message: $out"
  grep -q -- "--resume $run" <<<"$out" || fail "no hint how to go on: $out"
  "$rv" evolve --resume "$run" --set executor.probe=false "${slurm[@]}" >"$tmp/resume.log" 2>&1 ||
    fail "resume without the probe exited $?"
  expect_field "$run" 1 status failed
  expect_field "$run" 1 error "could not be launched on localhost"
  expect_field "$run" 2 error "every node shares"
  ;;
*)
  echo "unknown case $case_"; exit 2 ;;
esac

echo "slurm $case_: $fails failure(s)"
[ "$fails" -eq 0 ]
