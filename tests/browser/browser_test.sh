#!/usr/bin/env bash
# The feedback page end to end in a real browser: a small human-mode run
# (examples/presets/judge.toml with the fake trainer, on pendulum, one generation of three) opens
# its round; `revolvec feedback serve` serves it; judge_page.test.mjs drives
# Debian's Chromium headless through playwright-core (both videos play, a
# choice by mouse and by keyboard, aspects ticked, two judgements submitted,
# the database holds them, the admin page closes the round); then the run
# must finish its generation. Screenshots go to OUT/screenshots.
# Usage: browser_test.sh REVOLVEC FAKE_TRAINER OUT
set -euo pipefail
rv="$1"; fake="$2"; out="$3"
source "$(dirname "${BASH_SOURCE[0]}")/require_browser.sh"
rm -rf "$out"; mkdir -p "$out/screenshots"
run="$out/run"
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT

command="training.command=['$fake', '{program}', '--env', '{env}', '--steps', '{steps}', '--seed', '{seed}', '--out', '{out}']"
"$rv" evolve "$root/examples/presets/judge.toml" --run-dir "$run" --plain --interval 1 \
  --set run.task=pendulum --set run.generations=1 --set run.individuals=3 --set run.islands=1 \
  --set feedback.mode=human --set feedback.comparisons=1 --set feedback.poll_seconds=0.2 \
  --set training.steps=1000 --set "$command" >"$out/evolve.log" 2>&1 &
evolve_pid=$!
pids+=("$evolve_pid")

round_open() { [ -f "$run/run.db" ] && [[ "$("$rv" feedback status "$run" 2>/dev/null || true)" == *"round 0 open"* ]]; }
for _ in $(seq 240); do  # the round opens once the three are trained and rendered (bounded: 2 minutes)
  round_open && break
  if ! kill -0 "$evolve_pid" 2>/dev/null; then echo "FAIL: evolve ended early:"; cat "$out/evolve.log"; exit 1; fi
  sleep 0.5
done
round_open || { echo "FAIL: no round opened"; cat "$out/evolve.log"; exit 1; }

"$rv" feedback serve "$run" --port 0 >"$out/serve.log" 2>&1 &
pids+=("$!")
for _ in $(seq 100); do grep -q "admin page:" "$out/serve.log" && break; sleep 0.1; done
base="$(sed -n 's/.*listening on \(http:[^ ]*\).*/\1/p' "$out/serve.log")"
admin="$(sed -n 's/^admin page: //p' "$out/serve.log")"
[ -n "$base" ] && [ -n "$admin" ] || { echo "FAIL: the server did not start:"; cat "$out/serve.log"; exit 1; }
judge="$("$rv" feedback invite "$run" --count 1 --url "$base" | awk '{print $2}')"

node "$here/judge_page.test.mjs" "$judge" "$admin" "$out/screenshots" "$rv" "$run"

for _ in $(seq 300); do kill -0 "$evolve_pid" 2>/dev/null || break; sleep 0.2; done  # bounded: 60 s
if kill -0 "$evolve_pid" 2>/dev/null; then echo "FAIL: the run did not go on after the round closed"; exit 1; fi
set +e; wait "$evolve_pid"; code=$?; set -e
grep -q "best individual" "$out/evolve.log" && [ "$code" = 0 ] || { echo "FAIL: evolve exit $code:"; tail "$out/evolve.log"; exit 1; }
[[ "$("$rv" runs show "$run" --json)" == *'"status": "rated"'* ]] || { echo "FAIL: nothing rated"; exit 1; }
echo "browser: the human-mode generation finished after judging in the browser"
echo "browser: 1 passed, 0 failed"
