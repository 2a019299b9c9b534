#!/usr/bin/env bash
# The paper's comparison (figure 3) at small scale: revolve against eureka
# and the expert reward, with the same training budget, on the small
# environments, several seeds, the offline operator and automatic fitness.
# Writes OUT/table.md (best fitness per generation, mean over seeds, and the
# final best) and OUT/best_fitness.svg (best fitness so far per generation).
#
# Usage: bench/compare_strategies.sh [OUT]
#   REVOLVEC_TRAINER="cmd ..."  the training command before its arguments
#                               (default: "{revolvec} train", i.e. issue 5's trainer;
#                               "build/tests/rv_fake_trainer" shows the script working
#                               before real training exists: its numbers mean nothing)
#   REVOLVEC_SEEDS="1 2 3"  REVOLVEC_ENVS="loop pendulum"
#   REVOLVEC_PRESET=examples/presets/quick.toml  REVOLVEC_SET="training.steps=50000 ..."
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
build="${REVOLVEC_BUILD_DIR:-$root/build}"
out="$(realpath -m "${1:-$root/build/compare}")"
trainer="${REVOLVEC_TRAINER:-{revolvec\} train}"
seeds="${REVOLVEC_SEEDS:-1 2 3}"
envs="${REVOLVEC_ENVS:-loop pendulum}"
preset="${REVOLVEC_PRESET:-examples/presets/quick.toml}"
revolvec="$build/cli/revolvec"
[ -x "$revolvec" ] || { echo "compare: build revolvec first (scripts/build.sh)" >&2; exit 2; }
mkdir -p "$out/runs" "$out/expert"

# The training command as a TOML array: the trainer words, then the contract's arguments.
command="["
for w in $trainer; do command+="'$w', "; done
command+="'{program}', '--env', '{env}', '--steps', '{steps}', '--seed', '{seed}', '--out', '{out}', '--threads', '{threads}']"
extra=()
for s in ${REVOLVEC_SET:-}; do extra+=(--set "$s"); done

for env in $envs; do
  for seed in $seeds; do
    for strategy in revolve eureka; do
      run="$out/runs/$env-$strategy-$seed"
      if [ -f "$run/run.db" ]; then
        "$revolvec" evolve --resume "$run" --plain --interval 60 >"$run.log" 2>&1 || true
      else
        "$revolvec" evolve "$preset" --run-dir "$run" --plain --interval 60 \
          --set run.task="$env" --set run.seed="$seed" --set run.strategy="$strategy" \
          --set "training.command=$command" "${extra[@]}" >"$run.log" 2>&1 ||
          { echo "compare: $env $strategy seed $seed failed, see $run.log" >&2; exit 1; }
      fi
      echo "compare: $env $strategy seed $seed: $(tail -2 "$run.log" | head -1)"
    done
    # The expert reward, trained once per seed with the same steps.
    dir="$out/expert/$env-$seed"
    mkdir -p "$dir"
    steps=$(python3 -c "import tomllib,sys; print(tomllib.load(open('$preset','rb'))['training']['steps'])")
    for s in ${REVOLVEC_SET:-}; do  # an override of the budget applies to the expert too
      case "$s" in training.steps=*) steps="${s#training.steps=}" ;; esac
    done
    expert_cmd=$(echo "$trainer" | sed "s|{revolvec}|$revolvec|")
    $expert_cmd "envs/$env/expert.rv" --env "$env" --steps "$steps" --seed "$seed" --out "$dir" --threads 1 \
      >"$dir/train.log" 2>&1 || echo "compare: the expert training failed ($dir/train.log)" >&2
  done
done

python3 bench/compare_report.py "$out" "$envs" "$seeds"
