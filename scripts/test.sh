#!/usr/bin/env bash
# Sets up, builds and runs every test: unit and golden tests, CLI tests,
# then the parse+check fuzz target for a bounded time (REVOLVEC_FUZZ_SECONDS,
# default 60) on its seed corpus and regression inputs.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
scripts/setup.sh
scripts/build.sh
ctest --test-dir "${REVOLVEC_BUILD_DIR:-$root/build}" --output-on-failure -j "$(nproc)"
scripts/fuzz.sh "${REVOLVEC_FUZZ_SECONDS:-60}"
