#!/usr/bin/env bash
# What the slurm executor costs per generation against the local executor:
# the same small run (the quick preset, real `revolvec train` trainings of a
# few thousand steps) evolved once with each, on this machine. The slurm runs
# use a private single-node cluster (tests/slurm/cluster.sh, torn down on
# exit) with as many CPUs as the local executor has slots, so both run the
# same trainings two at a time. Per generation: from the first training's
# submission to the last result (the run database's events), median over
# the generations; the overhead column is the difference of medians to
# the local run. A second table does the same with trainings that sleep a
# fixed 2 s (the fake trainer), which takes the trainings' own variance
# (and the CPU load of a shared machine) out of the comparison. Run as root
# (slurmd).
#   bench/executor_overhead.sh [GENERATIONS [STEPS]]     (default 6, 2000)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
build="${REVOLVEC_BUILD_DIR:-$root/build}"
rv="$build/cli/revolvec"
[ -x "$rv" ] || { echo "executor_overhead: build revolvec first (scripts/build.sh)" >&2; exit 2; }
generations="${1:-6}" steps="${2:-2000}"
tmp="$(mktemp -d /tmp/revolvec-bench-slurm.XXXXXX)"
trap 'tests/slurm/cluster.sh down "$tmp/cluster"; rm -rf "$tmp"' EXIT
trap 'exit 1' INT TERM
eval "$(tests/slurm/cluster.sh up "$tmp/cluster")"

common=(--plain --set run.generations="$generations" --set run.individuals=4 --set training.steps="$steps"
        --set training.slots=2)
run() {  # run NAME --set ...: one run
  local name="$1"; shift
  "$rv" evolve examples/presets/quick.toml --run-dir "$tmp/$name" "${common[@]}" "$@" >"$tmp/$name.log" 2>&1 ||
    { echo "executor_overhead: the $name run failed:" >&2; tail -5 "$tmp/$name.log" >&2; exit 1; }
}
fake="$build/tests/rv_fake_trainer"
fake_command="training.command=['$fake', '{program}', '--env', '{env}', '--steps', '{steps}', '--seed', '{seed}', '--out', '{out}']"
for kind in real fixed; do
  extra=()
  [ "$kind" = real ] || extra=(--set "$fake_command")
  export REVOLVEC_FAKE_SLEEP_MS=2000
  run "${kind}_local" "${extra[@]}"
  run "${kind}_slurm_poll1" --set executor.kind=slurm --set executor.poll_seconds=1 "${extra[@]}"
  run "${kind}_slurm_poll10" --set executor.kind=slurm "${extra[@]}"
done

/usr/bin/python3 - "$tmp" "$generations" "$steps" <<'PY'
import sqlite3, statistics, sys
tmp, generations, steps = sys.argv[1], int(sys.argv[2]), sys.argv[3]

def per_generation(name):
    db = sqlite3.connect(f"file:{tmp}/{name}/run.db?mode=ro", uri=True)
    out = []
    for g in range(generations):
        (start,) = db.execute("SELECT MIN(time) FROM events WHERE generation=? AND kind='training'", (g,)).fetchone()
        (end,) = db.execute("SELECT MAX(time) FROM events WHERE generation=? AND kind IN ('trained','failed')",
                            (g,)).fetchone()
        out.append(end - start)
    return out

for kind, title in [("real", f"`revolvec train`, {steps} steps"), ("fixed", "the fake trainer sleeping 2 s")]:
    base = statistics.median(per_generation(f"{kind}_local"))
    print(f"{generations} generations of 4 trainings ({title}), 2 at a time; seconds from the first "
          "submission to the last result of a generation")
    print()
    print("| executor | median | min | max | overhead per generation (median) |")
    print("|---|---|---|---|---|")
    for name, label in [("local", "local (2 slots)"), ("slurm_poll1", "slurm, poll_seconds = 1"),
                        ("slurm_poll10", "slurm, poll_seconds = 10 (default)")]:
        t = per_generation(f"{kind}_{name}")
        m = statistics.median(t)
        over = "-" if name == "local" else f"{m - base:+.2f} s ({100 * (m - base) / base:+.0f}%)"
        print(f"| {label} | {m:.2f} s | {min(t):.2f} s | {max(t):.2f} s | {over} |")
    print()
PY
/usr/bin/python3 - "$tmp" <<'PY'
# Where the slurm executor's time goes, from the task logs' start stamps,
# the exit files' times and the run database's events (fixed-time runs).
import os, re, sqlite3, statistics, sys
tmp = sys.argv[1]
print("| slurm run | sbatch to first start | slot freed to next start | exit to noticed |")
print("|---|---|---|---|")
for name in ["fixed_slurm_poll1", "fixed_slurm_poll10"]:
    run = f"{tmp}/{name}"
    db = sqlite3.connect(f"file:{run}/run.db?mode=ro", uri=True)
    first, gaps, notice = [], [], []
    for (g,) in db.execute("SELECT DISTINCT generation FROM individuals"):
        tasks = []
        for (i,) in db.execute("SELECT id FROM individuals WHERE generation=? AND status!='invalid'", (g,)):
            d = f"{run}/individuals/{i}/train-1"
            start = float(re.search(r"started ([0-9.]+)", open(f"{d}/train.log").read()).group(1))
            end = os.path.getmtime(f"{d}/slurm-exit")
            (sub,) = db.execute("SELECT MIN(time) FROM events WHERE individual=? AND kind='training'", (i,)).fetchone()
            (got,) = db.execute("SELECT MIN(time) FROM events WHERE individual=? AND kind='trained'", (i,)).fetchone()
            tasks.append((start, end, sub, got))
        tasks.sort()
        ends = sorted(t[1] for t in tasks)
        for k, (start, end, sub, got) in enumerate(tasks):
            (first if k < 2 else gaps).append(start - (sub if k < 2 else ends[k - 2]))
            notice.append(got - end)
    m = lambda v: f"{statistics.median(v):.2f} s"
    print(f"| {name.replace('fixed_', '')} | {m(first)} | {m(gaps)} | {m(notice)} |")
print()
PY
grep -h "probe job" "$tmp"/*.log | sed 's/.*(\([0-9.]* s\) from sbatch.*/probe job: \1 from sbatch to its report/'
