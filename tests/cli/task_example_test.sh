#!/usr/bin/env bash
# The worked example of a MuJoCo task of your own (examples/tasks/reacher,
# docs/tasks.md) trains and evolves: a short SAC training beats the random
# policy's fitness, and `evolve` runs two generations on the folder with the
# offline operator and revolvec's own trainer.
# Usage: task_example_test.sh REVOLVEC TMPDIR   (run from the source tree)
set -euo pipefail
rv="$1"; tmp="$2"
rm -rf "$tmp"; mkdir -p "$tmp"
source "$(dirname "${BASH_SOURCE[0]}")/../shell/expect.sh"
task=examples/tasks/reacher

expect 0 'ok (task reacher' -- "$rv" task check "$task"
expect 0 'result.json: fitness' -- "$rv" train "$task/expert.rv" --task "$task" --steps 8000 --seed 0 --out "$tmp/train"
# The random policy's mean fitness over 20 episodes is 0.28 and the zero
# policy's 0.19 (docs/tasks.md); 8000 steps of SAC reach about 0.48.
trained=$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["fitness"])' "$tmp/train/result.json")
random=$(for s in $(seq 1 20); do "$rv" rollout --task "$task" --policy random --seed "$s" -o "$tmp/random.traj"; done |
         sed -n 's/.*fitness \([0-9.]*\).*/\1/p' | awk '{s += $1} END {print s / NR}')
if awk -v t="$trained" -v r="$random" 'BEGIN {exit !(t > r + 0.05)}'; then
  passes=$((passes + 1))
else
  echo "FAIL: SAC on the reacher reached fitness $trained, not clearly above the random policy's $random"
  fails=$((fails + 1))
fi

expect 0 'evolve: best individual' -- "$rv" evolve examples/presets/quick.toml --run-dir "$tmp/run" --plain \
  --set run.task="$task" --set run.generations=2 --set run.individuals=3 --set training.steps=500
expect 0 'reacher' -- "$rv" runs show "$tmp/run"
rated=$("$rv" runs show "$tmp/run" --json | grep -c '"status": "rated"' || true)
if [ "$rated" = 6 ]; then passes=$((passes + 1)); else echo "FAIL: $rated of 6 individuals rated"; fails=$((fails + 1)); fi
expect 0 'wrote individual' -- "$rv" runs best "$tmp/run" --emit "$tmp/best.rv"
expect 0 'for reacher(' -- cat "$tmp/best.rv"
expect 0 'ok' -- "$rv" check "$tmp/best.rv" --task "$task"

echo "task_example: $passes passed, $fails failed (SAC fitness $trained, random $random)"
[ "$fails" = 0 ]
