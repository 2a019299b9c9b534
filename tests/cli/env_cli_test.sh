#!/usr/bin/env bash
# Command-line tests of the environment commands: `envs`, `envs show`,
# `rollout`, `replay` and `render` (exit codes, output, files, errors).
# Run from the source root by ctest.
set -u
rv="$1"
fails=0
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

expect() {  # expect CODE DESCRIPTION -- COMMAND...
  local want="$1" what="$2"
  shift 3
  "$@" >"$tmp/out" 2>"$tmp/err"
  local got=$?
  if [ "$got" -ne "$want" ]; then
    echo "FAIL: $what: exit $got, want $want"
    sed 's/^/    /' "$tmp/out" "$tmp/err" | head -20
    fails=$((fails + 1))
  fi
}
contains() {  # contains FILE TEXT DESCRIPTION
  if ! grep -qF -- "$2" "$tmp/$1"; then
    echo "FAIL: $3: $1 lacks '$2'"
    sed 's/^/    /' "$tmp/$1" | head -20
    fails=$((fails + 1))
  fi
}

expect 0 "envs lists the environments" -- "$rv" envs
for name in driving humanoid door loop pendulum; do contains out "$name" "env list has $name"; done
contains out "Discrete(66)" "driving's action space"
expect 0 "envs show humanoid" -- "$rv" envs show humanoid
contains out "Box(-0.4, 0.4, 17)" "action space"
contains out "observation space: Box(376 values)" "observation space"
contains out "judged on:" "checkbox aspects"
contains out "reward expert_humanoid for humanoid" "expert reward"
expect 2 "envs show an unknown environment" -- "$rv" envs show nowhere
contains err "known: driving, humanoid, door, loop, pendulum" "known names"

expect 0 "the expert rewards check clean" -- "$rv" check --werror envs/*/expert.rv
expect 0 "rollout of the scripted loop driver" -- "$rv" rollout loop --policy scripted --seed 3 -o "$tmp/loop.rvtraj"
contains out "loop: 500 steps (truncated)" "rollout summary"
expect 0 "replay is bit for bit" -- "$rv" replay "$tmp/loop.rvtraj"
contains out "replay bit for bit" "replay summary"
expect 0 "render a picture" -- "$rv" render "$tmp/loop.rvtraj" -o "$tmp/loop.png"
[ -s "$tmp/loop.png" ] || { echo "FAIL: no PNG written"; fails=$((fails + 1)); }
expect 0 "rollout of the pendulum" -- "$rv" rollout pendulum --steps 30 -o "$tmp/p.rvtraj"
expect 0 "render a video" -- "$rv" render "$tmp/p.rvtraj" -o "$tmp/p.webm" --width 160 --height 120
contains out "frames at 25.0 fps" "video summary"
[ -s "$tmp/p.webm" ] || { echo "FAIL: no video written"; fails=$((fails + 1)); }

expect 2 "rollout of an unknown environment" -- "$rv" rollout nowhere -o "$tmp/x.rvtraj"
expect 2 "no scripted humanoid" -- "$rv" rollout humanoid --policy scripted -o "$tmp/x.rvtraj"
contains err "humanoid has no scripted policy" "message"
expect 2 "render a missing trajectory" -- "$rv" render "$tmp/none.rvtraj" -o "$tmp/x.webm"
contains err "cannot open the trajectory file" "message"
echo "not a trajectory" >"$tmp/bad.rvtraj"
expect 2 "render a foreign file" -- "$rv" render "$tmp/bad.rvtraj" -o "$tmp/x.webm"
contains err "not a revolvec trajectory file" "message"
expect 2 "render to an unknown format" -- "$rv" render "$tmp/p.rvtraj" -o "$tmp/x.avi"
expect 2 "odd video size" -- "$rv" render "$tmp/p.rvtraj" -o "$tmp/x.mp4" --width 161

if [ "$fails" -ne 0 ]; then
  echo "$fails environment CLI test(s) failed"
  exit 1
fi
echo "all environment CLI tests passed"
