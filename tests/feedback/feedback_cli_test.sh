#!/usr/bin/env bash
# `revolvec feedback` from the command line: exit codes and messages for
# bad input, invitations, status, a port that is taken, and a server
# stopped by SIGTERM. Usage: feedback_cli_test.sh REVOLVEC FAKE_TRAINER TMPDIR
set -euo pipefail
rv="$1"; fake="$2"; tmp="$3"
rm -rf "$tmp"; mkdir -p "$tmp"
source "$(dirname "${BASH_SOURCE[0]}")/../shell/expect.sh"
command="training.command=['$fake', '{program}', '--env', '{env}', '--steps', '{steps}', '--seed', '{seed}', '--out', '{out}']"
run="$tmp/run"
expect 0 'best individual' -- "$rv" evolve examples/presets/judge.toml --run-dir "$run" --plain \
  --set run.generations=1 --set run.individuals=2 --set feedback.mode=auto --set "$command"

expect 2 'judge not in {serve,invite,status}' -- "$rv" feedback judge "$run"
expect 2 'no run database' -- "$rv" feedback invite "$tmp/nothing"
expect 2 'not in' -- "$rv" feedback invite "$run" --count 0
expect 0 'evaluator-2  http://example.org:9000/judge?token=[0-9a-f]\{32\}' -- \
  "$rv" feedback invite "$run" --count 2 --url http://example.org:9000/
expect 0 'no round open' -- "$rv" feedback status "$run"
expect 0 '"name": "evaluator-1"' -- "$rv" feedback status "$run" --json

"$rv" feedback serve "$run" --port 0 >"$tmp/serve.log" 2>&1 &
pid=$!
for _ in $(seq 100); do grep -q "admin page:" "$tmp/serve.log" && break; sleep 0.1; done
port="$(sed -n 's/.*listening on http:[^ ]*:\([0-9]*\).*/\1/p' "$tmp/serve.log")"
expect 2 'cannot listen on 127.0.0.1:'"$port" -- timeout 20 "$rv" feedback serve "$run" --port "$port"
kill -TERM "$pid"
set +e; wait "$pid"; code=$?; set -e
if [ "$code" = 0 ] && grep -q "feedback server stopped" "$tmp/serve.log"; then passes=$((passes + 1)); else
  echo "FAIL: the server did not stop cleanly on SIGTERM (exit $code)"; cat "$tmp/serve.log"; fails=$((fails + 1)); fi

echo "feedback_cli: $passes passed, $fails failed"
[ "$fails" = 0 ]
