#!/usr/bin/env bash
# What `revolvec report` costs on a run the size of the paper's (issue 21):
# a 7x16 run (13 islands) of the fake trainer (1,000 steps per training, no
# videos), then its report written three times. Prints the report's size
# and the fastest of the three wall times, and fails when the report is 5 MB
# or more or took 10 s or more. About a minute, most of it the run.
#   bench/report_size.sh [OUT_DIR]     (default build/bench_report)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${REVOLVEC_BUILD_DIR:-$root/build}"
rv="$build/cli/revolvec"
fake="$build/tests/rv_fake_trainer"
out="${1:-$build/bench_report}"
[ -x "$rv" ] && [ -x "$fake" ] || { echo "report_size: build revolvec and rv_fake_trainer first" >&2; exit 2; }
rm -rf "$out"; mkdir -p "$out"
command="training.command=['$fake', '{program}', '--task', '{task}', '--steps', '{steps}', '--seed', '{seed}', '--out', '{out}']"
ms() { echo $(($(date +%s%N) / 1000000)); }
start=$(ms)
"$rv" evolve "$root/examples/presets/quick.toml" --run-dir "$out/run" --plain \
  --set run.generations=7 --set run.individuals=16 --set run.islands=13 --set run.island_capacity=8 \
  --set training.slots=4 --set training.steps=1000 --set "$command" >"$out/evolve.log" 2>&1
echo "report_size: 7x16 run evolved in $(( ($(ms) - start) / 1000 )) s"
best=""
for _ in 1 2 3; do
  t0=$(ms)
  "$rv" report "$out/run" -o "$out/report.html" >/dev/null
  t=$(( $(ms) - t0 ))
  if [ -z "$best" ] || [ "$t" -lt "$best" ]; then best=$t; fi
done
bytes=$(stat -c %s "$out/report.html")
printf "%-28s %12s %8s\n" "report" "bytes" "ms"
printf "%-28s %12d %8d\n" "7x16, fake trainer, no video" "$bytes" "$best"
[ "$bytes" -lt $((5 * 1024 * 1024)) ] || { echo "report_size: FAIL: the report is 5 MB or more"; exit 1; }
[ "$best" -lt 10000 ] || { echo "report_size: FAIL: writing the report took 10 s or more"; exit 1; }
echo "report_size: under 5 MB and 10 s"
