#!/usr/bin/env bash
# `revolvec evolve` and `revolvec runs` from the command line: exit codes,
# messages, a small run with the fake trainer, and reading it back.
# Usage: evolve_cli_test.sh REVOLVEC FAKE_TRAINER TMPDIR
set -euo pipefail
rv="$1"; fake="$2"; tmp="$3"
rm -rf "$tmp"; mkdir -p "$tmp"
source "$(dirname "${BASH_SOURCE[0]}")/../shell/expect.sh"
command="training.command=['$fake', '{program}', '--env', '{env}', '--steps', '{steps}', '--seed', '{seed}', '--out', '{out}']"

printf '[run]\ngenerations = "two"\n[trainng]\n' >"$tmp/bad.toml"
expect 2 'run.generations. must be an integer' -- "$rv" evolve "$tmp/bad.toml"
expect 2 'unknown table .trainng.' -- "$rv" evolve "$tmp/bad.toml"
expect 2 'give a configuration file, or --resume' -- "$rv" evolve
expect 2 'run.task: .nowhere. is neither a built-in task' -- "$rv" evolve examples/presets/quick.toml --run-dir "$tmp/x" --set run.task=nowhere
expect 2 'llm.model is not set' -- "$rv" evolve examples/presets/quick.toml --run-dir "$tmp/y" --set operator.kind=llm
expect 2 'needs an API key in \$REVOLVEC_TEST_NO_KEY' -- "$rv" evolve examples/presets/quick.toml --run-dir "$tmp/y" \
  --set operator.kind=llm --set llm.model=gpt-4o --set llm.api_key_env=REVOLVEC_TEST_NO_KEY

# --dry-run prints what generation 0 would submit and creates nothing.
expect 0 '#SBATCH --array=0-2' -- "$rv" evolve examples/presets/quick.toml --run-dir "$tmp/dry" --dry-run \
  --set executor.kind=slurm --set run.individuals=3 --set executor.partition=gpu
expect 0 '#SBATCH --partition=gpu' -- "$rv" evolve examples/presets/quick.toml --run-dir "$tmp/dry" --dry-run \
  --set executor.kind=slurm --set executor.partition=gpu
expect 0 "individuals/6/train-1/train.log" -- "$rv" evolve examples/presets/quick.toml --run-dir "$tmp/dry" --dry-run
# With two seeds each, every individual's second seed is listed too, and the budget counts them.
expect 0 "individuals/6/seed-1-1/train.log" -- "$rv" evolve examples/presets/quick.toml --run-dir "$tmp/dry" --dry-run \
  --set training.seeds_per_individual=2
expect 0 "x 2 seed(s) = 48 trainings, then 2 x 3 = 6 for the final re-evaluation; 1080000 environment steps" -- \
  "$rv" evolve examples/presets/quick.toml --run-dir "$tmp/dry" --dry-run --set training.seeds_per_individual=2
expect 2 '--dry-run previews a new run' -- "$rv" evolve --resume "$tmp/dry" --dry-run
expect 2 'executor.time_limit. must be a Slurm time' -- "$rv" evolve examples/presets/quick.toml --run-dir "$tmp/dry" \
  --dry-run --set executor.time_limit=soon
[ ! -e "$tmp/dry" ] || { echo "FAIL: --dry-run created the run directory"; fails=$((fails + 1)); }
# The slurm executor on a machine without Slurm's commands.
expect 2 'sbatch. was not found on PATH. Install Slurm.s client commands' -- env PATH=/nonexistent "$rv" evolve \
  examples/presets/quick.toml --run-dir "$tmp/noslurm" --set executor.kind=slurm
expect 2 'was not found on PATH' -- env PATH=/nonexistent "$rv" evolve --resume "$tmp/noslurm" --set executor.probe=false

run="$tmp/run"
expect 0 'evolve: best individual' -- "$rv" evolve examples/presets/quick.toml --run-dir "$run" --plain \
  --set run.generations=2 --set run.individuals=3 --set "$command"
expect 2 'exists already' -- "$rv" evolve examples/presets/quick.toml --run-dir "$run" --set "$command"
expect 0 'finished' -- "$rv" evolve --resume "$run" --plain
expect 0 'generation  phase' -- "$rv" runs show "$run"
expect 0 '"status": "rated"' -- "$rv" runs show "$run" --json
expect 0 'best: individual' -- "$rv" runs best "$run"
expect 0 'wrote individual' -- "$rv" runs best "$run" --emit "$tmp/best.rv"
expect 0 'ok' -- "$rv" check "$tmp/best.rv"
expect 0 '#[0-9]* gen' -- "$rv" runs lineage "$run"
expect 1 '@@' -- "$rv" diff --run "$run" 1 4
expect 2 'no individual 99' -- "$rv" diff --run "$run" 1 99
expect 0 'run  *loop  *revolve  *2 of 2' -- "$rv" runs list "$tmp"
expect 1 'no feedback round is open' -- "$rv" runs close-round "$run"
expect 2 'no run database' -- "$rv" runs show "$tmp/nothing"
[ ! -e "$tmp/x" ] && [ ! -e "$tmp/y" ] || { echo "FAIL: a refused run left a directory"; fails=$((fails + 1)); }

# A disk that fills up mid-run (a file-size limit stands in for it): the run
# stops with a clear message, resumes once there is room, and ends exactly
# like a run that was never interrupted.
small=(--plain --set run.generations=3 --set run.individuals=4 --set "$command")
expect 2 'is the disk full' -- bash -c 'trap "" XFSZ; ulimit -f 120; exec "$@"' _ "$rv" evolve \
  examples/presets/quick.toml --run-dir "$tmp/full" "${small[@]}"
expect 0 'finished' -- "$rv" evolve --resume "$tmp/full" --plain
expect 0 'finished' -- "$rv" evolve examples/presets/quick.toml --run-dir "$tmp/roomy" "${small[@]}"
if ! diff <("$rv" runs show "$tmp/full" | tail -n +2) <("$rv" runs show "$tmp/roomy" | tail -n +2) >/dev/null; then
  echo "FAIL: the run resumed after a full disk differs from an uninterrupted one"; fails=$((fails + 1))
else
  passes=$((passes + 1))
fi

echo "evolve_cli: $passes passed, $fails failed"
[ "$fails" -eq 0 ]
