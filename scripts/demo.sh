#!/usr/bin/env bash
# The main job on its embedded default, from a fresh machine: install the
# packages, build, then check, format and diff the shipped reward programs
# (the paper's best rewards, its expert rewards and a mutation). No network
# beyond Debian's package mirror, no API key.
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
