#!/usr/bin/env bash
# The main job on its embedded default, from a fresh machine: install the
# packages, build, check the shipped reward programs, then evolve rewards
# with the quick preset (the small `loop` driving task, the offline
# operator, real DQN trainings: a few minutes on two cores) and show the
# best program against the expert reward it started from. No network beyond
# Debian's package mirror, no API key.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
scripts/setup.sh
scripts/build.sh
rv="${REVOLVEC_BUILD_DIR:-$root/build}/cli/revolvec"

echo
echo "== revolvec check: the rewards of the paper's appendices C and G"
"$rv" check examples/paper/*.rv
echo
echo "== revolvec check: a reward with mistakes an LLM makes"
"$rv" check examples/invalid/draft.rv || true
echo
echo "== revolvec fmt --check: every shipped program is in canonical form"
"$rv" fmt --check examples/paper/*.rv && echo "all in canonical form"
echo
echo "== revolvec diff: the mutation of appendix F (box 12) applied to box 14"
"$rv" diff examples/paper/box14_revolve_auto_driving.rv examples/paper/box12_mutation_of_box14.rv || true

echo
echo "== revolvec evolve: the quick preset (offline operator, 4 generations of 6 trainings)"
run="${REVOLVEC_BUILD_DIR:-$root/build}/demo/quick"
rm -rf "$run"
"$rv" evolve examples/presets/quick.toml --run-dir "$run" --plain --interval 30
echo
"$rv" runs show "$run"
echo
echo "== revolvec diff: the expert reward against the best evolved program"
"$rv" runs best "$run" --emit "$run/best_program.rv" >/dev/null
"$rv" diff envs/loop/expert.rv "$run/best_program.rv" || true

echo
echo "== revolvec report: the quick run as one HTML file (opens offline)"
"$rv" report "$run" -o "$run/report.html"
echo "open $run/report.html in a browser"
