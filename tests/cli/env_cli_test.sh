#!/usr/bin/env bash
# Command-line tests of the task commands: `tasks` (alias `envs`), `tasks
# show`, `task new`, `task check`, `rollout`, `replay` and `render` (exit
# codes, output, files, errors).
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

expect 0 "envs is tasks" -- "$rv" envs
expect 0 "tasks lists the tasks" -- "$rv" tasks
for name in driving humanoid door loop pendulum; do contains out "$name" "env list has $name"; done
contains out "Discrete(66)" "driving's action space"
expect 0 "tasks show humanoid" -- "$rv" tasks show humanoid
contains out "Box(-0.4, 0.4, 17)" "action space"
contains out "observation space: Box(376 values)" "observation space"
contains out "judged on:" "checkbox aspects"
contains out "reward expert_humanoid for humanoid" "expert reward"
expect 2 "tasks show an unknown task" -- "$rv" tasks show nowhere
contains err "neither a built-in task (driving, humanoid, door, loop, pendulum) nor a task folder" "known names"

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

# Task folders of one's own (docs/tasks.md).
expect 0 "task new with a model" -- "$rv" task new myarm --mujoco examples/tasks/reacher/reacher.xml --dir "$tmp"
contains out "wrote $tmp/myarm" "scaffold summary"
cp "$tmp/myarm/task.toml" "$tmp/scaffold.toml"
contains scaffold.toml '# shoulder_angle = "qpos:shoulder"' "joints listed as candidates"
contains scaffold.toml '# fingertip_position = "site_pos:fingertip"' "sites listed as candidates"
contains scaffold.toml '# elbow_motor_force = "actuator_force:elbow_motor"' "actuators listed as candidates"
expect 0 "the scaffold checks" -- "$rv" task check "$tmp/myarm"
contains out "task myarm: 3 variables, 0 aspects, simulator mujoco" "check summary"
expect 0 "the scaffold rolls out" -- "$rv" rollout "$tmp/myarm" --steps 10 -o "$tmp/myarm.rvtraj"
expect 2 "task new over an existing folder" -- "$rv" task new myarm --dir "$tmp"
contains err "exists already" "message"
expect 2 "task new with a model MuJoCo refuses" -- "$rv" task new bad --mujoco tests/golden/tasks/RV5008_model_refused/broken.xml --dir "$tmp"
contains err "MuJoCo cannot compile the model" "MuJoCo's message"
[ ! -e "$tmp/bad" ] || { echo "FAIL: a refused model left a folder"; fails=$((fails + 1)); }
expect 0 "task new for an external trainer" -- "$rv" task new outside --dir "$tmp"
expect 0 "the external scaffold checks" -- "$rv" task check "$tmp/outside"
contains out "simulator external" "external summary"
expect 2 "no simulator for an external task" -- "$rv" rollout "$tmp/outside" -o "$tmp/x.rvtraj"
expect 1 "task check reports a broken folder" -- "$rv" task check tests/golden/tasks/RV5007_actions_size
contains err "task.toml:11:8: error[RV5007]: actions.size is 3" "diagnostic with its place"
# fitness.only_on_success with its success from the fitness program's `success = c`, and without one
cp -r tests/data/tasks/reacher_success "$tmp/nosuccess"
grep -v "^    success = " tests/data/tasks/reacher_success/fitness.rv > "$tmp/nosuccess/fitness.rv"
expect 0 "a fitness program's success output serves only_on_success" -- "$rv" task check tests/data/tasks/reacher_success
expect 1 "only_on_success with no success anywhere" -- "$rv" task check "$tmp/nosuccess"
contains err "needs episode.success_when, or a \`success = c\` output in fitness.rv" "the missing success is named"
expect 2 "task check of a file" -- "$rv" task check examples/tasks/reacher/task.toml
expect 0 "tasks lists a folder beside the built-ins" -- "$rv" tasks examples/tasks/reacher
contains out "reacher" "folder listed"
expect 0 "check a program against a task folder" -- "$rv" check --task examples/tasks/reacher examples/tasks/reacher/expert.rv
expect 1 "a program for a folder without --task" -- "$rv" check examples/tasks/reacher/expert.rv
contains err "unknown environment \`reacher\`" "the task is not built in"
expect 0 "rollout of a folder task" -- "$rv" rollout examples/tasks/reacher --seed 2 -o "$tmp/reacher.rvtraj"
contains out "50 steps (truncated)" "rollout summary"
expect 0 "replay of a folder task" -- "$rv" replay "$tmp/reacher.rvtraj"
expect 0 "video of a folder task" -- "$rv" render "$tmp/reacher.rvtraj" -o "$tmp/reacher.webm" --width 160 --height 120
[ -s "$tmp/reacher.webm" ] || { echo "FAIL: no reacher video"; fails=$((fails + 1)); }

if [ "$fails" -ne 0 ]; then
  echo "$fails environment CLI test(s) failed"
  exit 1
fi
echo "all environment CLI tests passed"
