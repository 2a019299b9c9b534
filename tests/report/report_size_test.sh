#!/usr/bin/env bash
# The report stays small on a run the size of the paper's (issue 21): a 7x16
# run (13 islands) of the fake trainer without videos, then its report,
# which must be under 5 MB. Only the size is checked; what writing it costs
# in time is bench/report_size.sh's to print. The fake trainer's output does
# not grow with --steps, so the run trains 1 step per individual to stay
# cheap (about half a minute on two loaded cores, nearly all of it the run).
# Usage: report_size_test.sh REVOLVEC FAKE_TRAINER OUT
set -euo pipefail
rv="$1"; fake="$2"; out="$3"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
limit=$((5 * 1024 * 1024))
rm -rf "$out"; mkdir -p "$out"
command="training.command=['$fake', '{program}', '--task', '{task}', '--steps', '{steps}', '--seed', '{seed}', '--out', '{out}']"
"$rv" evolve "$root/examples/presets/quick.toml" --run-dir "$out/run" --plain \
  --set run.generations=7 --set run.individuals=16 --set run.islands=13 --set run.island_capacity=8 \
  --set training.slots=4 --set training.steps=1 --set "$command" >"$out/evolve.log" 2>&1 \
  || { echo "FAIL: evolve:"; tail "$out/evolve.log"; exit 1; }
"$rv" report "$out/run" -o "$out/report.html" >"$out/report.log" 2>&1 \
  || { echo "FAIL: report:"; cat "$out/report.log"; exit 1; }
individuals=$(find "$out/run/individuals" -mindepth 1 -maxdepth 1 -type d | wc -l)
[ "$individuals" -eq 112 ] || { echo "FAIL: the run has $individuals individuals, not 7x16 = 112"; exit 1; }
bytes=$(stat -c %s "$out/report.html")
echo "report_size: 7x16 run, no videos: $bytes bytes (limit $limit)"
[ "$bytes" -lt "$limit" ] || { echo "FAIL: the report is 5 MB or more"; exit 1; }
echo "report_size: 1 passed, 0 failed"
