#!/usr/bin/env bash
# Prints the environment tables of docs/environments.md: steps per second
# on one thread, the wrapper's overhead over raw mj_step calls, rendering
# frames per second at 320x240, and the fitness of baseline policies.
# Usage: bench/run_envs.sh [SCALE]   (SCALE > 1 divides the work, for a quick look)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
scripts/build.sh >/dev/null
build="${REVOLVEC_BUILD_DIR:-$root/build}"
"$build/bench/bench_envs" "${1:-1}"
