#!/usr/bin/env bash
# Builds the libFuzzer target (clang-16, address and undefined-behaviour
# sanitizers) in build-fuzz/ and runs it for the given number of seconds
# (default 60) over the seed corpus in fuzz/corpus/ (examples, golden tests
# and regression inputs). Any crash, sanitizer report or timeout fails.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-60}"
build="$root/build-fuzz"
if [ ! -f "$build/build.ninja" ]; then
  CC=clang-16 CXX=clang++-16 cmake -S "$root" -B "$build" -G Ninja \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DREVOLVEC_FUZZ=ON
fi
cmake --build "$build" -j "$(nproc)"
work="$build/corpus"
mkdir -p "$work"
seeds=("$root/fuzz/corpus/seeds" "$root/fuzz/corpus/regressions" "$root/examples" "$root/tests/golden/pass" "$root/tests/golden/fail" "$root/tests/data/drafts")
"$build/fuzz/fuzz_check" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
  -max_len=65536 -print_final_stats=1 -artifact_prefix="$build/" "$work" "${seeds[@]}"
