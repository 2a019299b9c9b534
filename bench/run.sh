#!/usr/bin/env bash
# Prints the front-end latency table (docs/performance.md): revolvec's
# parse + check of the paper's rewards, and beside it what Python spends
# compiling box 13's source (with no checking at all). Medians and 95th
# percentiles over 2000 runs; the machine is shared, so compare ratios.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
scripts/build.sh >/dev/null
build="${REVOLVEC_BUILD_DIR:-$root/build}"
echo "## Front end: text to checked program"
echo
"$build/bench/bench_frontend" examples/paper "${1:-2000}"
echo
if /usr/bin/python3 -c 'import numpy' 2>/dev/null; then
  read -r p50 p95 < <(/usr/bin/python3 bench/python_compile.py "${1:-2000}")
  echo "Python baseline, box 13: compile() + define the function, which checks nothing: p50 ${p50} us, p95 ${p95} us"
else
  echo "Python baseline skipped: /usr/bin/python3 has no numpy"
fi
echo
echo "## Reward programs: cost per step, batched, compile latency"
echo
pyjson="$(mktemp)"
if /usr/bin/python3 -c 'import numpy' 2>/dev/null; then
  /usr/bin/python3 bench/reward_python.py > "$pyjson"
  "$build/bench/bench_reward" --python "$pyjson"
else
  echo "(Python/numpy columns skipped: /usr/bin/python3 has no numpy)"
  "$build/bench/bench_reward"
fi
echo
echo "## The JIT's short O2 step pipelines against LLVM's whole O2 pipeline, on generated programs"
echo
"$build/bench/bench_pipeline" 60
echo
echo "## Training: updates/s, acting, end-to-end steps/s against a PyTorch reference"
echo
if /usr/bin/python3 -c 'import torch, numpy' 2>/dev/null; then
  /usr/bin/python3 bench/rl_python.py > "$pyjson"
  "$build/bench/bench_rl" --python "$pyjson"
else
  echo "(PyTorch columns skipped: /usr/bin/python3 has no torch)"
  "$build/bench/bench_rl"
fi
rm -f "$pyjson"
echo
echo "## The slurm executor's cost per generation against the local executor"
echo
if command -v slurmctld >/dev/null && [ "$(id -u)" -eq 0 ]; then
  bench/executor_overhead.sh
else
  echo "(skipped: needs the Slurm packages and root; docs/evolution.md has the last result)"
fi
