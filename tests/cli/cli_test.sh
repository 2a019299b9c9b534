#!/usr/bin/env bash
# Command-line tests of the `revolvec` binary: exit codes (0 clean, 1 program
# errors, 2 usage or I/O), output streams and formats, fmt --write/--check,
# diff and the reference commands. Run from the source root by ctest.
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

ex=examples/paper
expect 0 "check a valid program" -- "$rv" check "$ex/box13_revolve_driving.rv"
contains out "ok (reward box13 for driving, 5 components)" "check prints a summary"
expect 0 "check every example" -- "$rv" check "$ex"/*.rv
expect 1 "check a program with errors" -- "$rv" check tests/golden/fail/RV1005_unknown_name.rv
contains err "error[RV1005]: unknown name \`sped\`" "diagnostic on stderr"
contains err "help: did you mean \`speed\`?" "suggestion"
expect 2 "check a missing file" -- "$rv" check "$tmp/nope.rv"
expect 2 "check a directory" -- "$rv" check "$tmp"
expect 2 "unknown option" -- "$rv" check --frobnicate x.rv
expect 2 "no subcommand" -- "$rv"
# Repeatable options take one value each, so a file after them stays positional.
expect 0 "check --dump before the file" -- "$rv" check --dump tokens "$ex/box13_revolve_driving.rv"
expect 0 "train --set before the file" -- "$rv" train --set sac.hidden=[8] --set sac.learning_starts=20 \
  envs/pendulum/expert.rv --steps 60 --out "$tmp/train_set"
contains out "fitness" "train with --set before the file ran"
expect 2 "unknown --env" -- "$rv" check --env nowhere "$ex/box13_revolve_driving.rv"
expect 1 "--env overrides the program's environment" -- "$rv" check --env humanoid "$ex/box13_revolve_driving.rv"
expect 0 "--schema with a user schema" -- "$rv" check --schema tests/golden/schemas/mysim.toml tests/golden/pass/custom_schema.rv
expect 2 "--schema with a broken schema" -- "$rv" check --schema tests/golden/schema/RV4002_structure.toml tests/golden/pass/custom_schema.rv
contains err "error[RV4002]" "schema diagnostics"
expect 0 "warnings alone keep exit 0" -- "$rv" check tests/golden/fail/RV3002_unused_input.rv
expect 1 "--werror fails on warnings" -- "$rv" check --werror tests/golden/fail/RV3002_unused_input.rv
expect 1 "json output" -- "$rv" check --format json tests/golden/fail/RV1005_unknown_name.rv
/usr/bin/python3 - "$tmp/out" <<'PY' || fails=$((fails + 1))
import json, sys
doc = json.load(open(sys.argv[1]))
assert doc["errors"] == 1, doc
d = doc["diagnostics"][0]
assert d["code"] == "RV1005" and d["line"] == 2 and d["replacement"] == "speed", d
assert "sped" in d["source_line"], d
PY
expect 0 "--dump checked" -- "$rv" check --dump checked "$ex/box15_revolve_humanoid.rv"
contains out "== checked" "dump header"
expect 1 "colour on request" -- "$rv" check --color=always tests/golden/fail/RV1005_unknown_name.rv
contains err $'\x1b[' "ANSI colour codes"
expect 1 "no colour when piped" -- "$rv" check tests/golden/fail/RV1005_unknown_name.rv
if grep -q $'\x1b\[' "$tmp/err"; then echo "FAIL: colour in piped output"; fails=$((fails + 1)); fi

# fmt
expect 0 "fmt --check on the examples" -- "$rv" fmt --check "$ex"/*.rv
expect 1 "fmt --check on accepted aliases" -- "$rv" fmt --check tests/golden/pass/aliases.rv
printf 'reward r for driving( speed : float ) { component c = (speed*2.0)+1.0 }' > "$tmp/ugly.rv"
expect 1 "fmt --check on a non-canonical file" -- "$rv" fmt --check "$tmp/ugly.rv"
expect 0 "fmt prints the canonical form" -- "$rv" fmt "$tmp/ugly.rv"
contains out "    component c = speed * 2.0 + 1.0" "canonical text"
expect 0 "fmt --write" -- "$rv" fmt --write "$tmp/ugly.rv"
expect 0 "fmt --check after --write" -- "$rv" fmt --check "$tmp/ugly.rv"
printf 'reward r for driving(speed: float) { component c = (speed }' > "$tmp/broken.rv"
cp "$tmp/broken.rv" "$tmp/broken.orig"
expect 1 "fmt --write refuses a broken file" -- "$rv" fmt --write "$tmp/broken.rv"
cmp -s "$tmp/broken.rv" "$tmp/broken.orig" || { echo "FAIL: fmt changed a broken file"; fails=$((fails + 1)); }

# diff
expect 1 "diff of a mutation" -- "$rv" diff "$ex/box14_revolve_auto_driving.rv" "$ex/box12_mutation_of_box14.rv"
contains out "~ smooth_driving_bonus (changed)" "component summary"
contains out "+    component smooth_driving_bonus = exp(-temp_smoothness * (smoothness_factor ** 2" "line diff"
expect 0 "diff of identical programs" -- "$rv" diff "$ex/box13_revolve_driving.rv" "$ex/box13_revolve_driving.rv"
expect 1 "diff --format json" -- "$rv" diff --format json "$ex/box14_revolve_auto_driving.rv" "$ex/box12_mutation_of_box14.rv"
/usr/bin/python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert [c["name"] for c in d["components"] if c["change"]!="unchanged"]==["smooth_driving_bonus"]' "$tmp/out" || fails=$((fails + 1))
expect 2 "diff with a broken program" -- "$rv" diff "$tmp/broken.rv" "$ex/box13_revolve_driving.rv"

# eval and compile
printf '{"speed": 9.5, "collision": false, "min_pos": 0.2, "action_list": [0.1, 0.12, 0.1, 0.05]}' > "$tmp/vars.json"
expect 0 "eval with the JIT" -- "$rv" eval "$ex/box13_revolve_driving.rv" --input "$tmp/vars.json"
contains out "total = 1.0" "eval prints the total"
contains out "  speed_reward = 1.6947826703147382" "eval prints the components"
cp "$tmp/out" "$tmp/jit.out"
expect 0 "eval with the interpreter" -- "$rv" eval "$ex/box13_revolve_driving.rv" --input "$tmp/vars.json" --engine interp
cmp -s "$tmp/out" "$tmp/jit.out" || { echo "FAIL: interp and jit print different values"; fails=$((fails + 1)); }
# REVOLVEC_JIT_PERF=1: a perf jitdump that names the compiled step function;
# without it, none.
mkdir -p "$tmp/dump_on" "$tmp/dump_off"
expect 0 "eval with the perf listener" -- env JITDUMPDIR="$tmp/dump_on" REVOLVEC_JIT_PERF=1 "$rv" eval "$ex/box13_revolve_driving.rv" --input "$tmp/vars.json"
dump="$(find "$tmp/dump_on" -name 'jit-*.dump' | head -1)"
if [ -z "$dump" ] || ! grep -aq '_step' "$dump"; then
  echo "FAIL: REVOLVEC_JIT_PERF=1 wrote no jitdump naming the step function"; fails=$((fails + 1))
fi
expect 0 "eval without the perf listener" -- env JITDUMPDIR="$tmp/dump_off" "$rv" eval "$ex/box13_revolve_driving.rv" --input "$tmp/vars.json"
[ -z "$(find "$tmp/dump_off" -name 'jit-*.dump')" ] || { echo "FAIL: a jitdump without REVOLVEC_JIT_PERF"; fails=$((fails + 1)); }
printf '{"speed": 1.0, "collision": true, "min_pos": 0, "action_list": [0,0,0,0]}\n{"speed": 9.0, "collision": false, "min_pos": "nan", "action_list": [0,0,0,0]}\n' > "$tmp/vars.jsonl"
expect 0 "eval on JSON lines" -- "$rv" eval "$ex/box13_revolve_driving.rv" --input "$tmp/vars.jsonl"
/usr/bin/python3 - "$tmp/out" <<'PY' || fails=$((fails + 1))
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1])]
assert len(lines) == 2, lines
assert lines[0]["total"] == -1.0 and lines[0]["components"]["collision_penalty"] == -100.0, lines[0]
assert lines[1]["components"]["position_reward"] == "nan" and lines[1]["total"] == "nan", lines[1]
PY
expect 1 "eval --nonfinite error on a NaN" -- "$rv" eval "$ex/box13_revolve_driving.rv" --input "$tmp/vars.jsonl" --nonfinite error
contains err "is nan" "non-finite message"
expect 0 "eval --nonfinite zero" -- "$rv" eval "$ex/box13_revolve_driving.rv" --input "$tmp/vars.jsonl" --nonfinite zero
printf '{"speed": 9.5}' > "$tmp/partial.json"
expect 2 "eval with a missing input" -- "$rv" eval "$ex/box13_revolve_driving.rv" --input "$tmp/partial.json"
contains err "reads \`collision\`, which is missing" "missing input message"
printf '{"speed": 9.5, "collision": false, "min_pos": 0, "action_list": [0, 0], "warp": 1}' > "$tmp/bad.json"
expect 2 "eval with a wrong array length" -- "$rv" eval "$ex/box13_revolve_driving.rv" --input "$tmp/bad.json"
# a matrix input given as rows or flat, and a matrix of the wrong shape
hand=tests/golden/schemas/hand.toml
grasp=tests/golden/pass/matrices.rv
printf '{"fingertips": [[0,0,0],[0.01,0,0],[1,1,1],[0,0.02,0],[2,0,0]], "object_pose": [0,0,0,1,0,0,0], "contact_points": [[0,0,0],[0,0,0],[0,0,0],[0,0,0]]}' > "$tmp/rows.json"
expect 0 "eval a matrix input given as rows" -- "$rv" eval "$grasp" --schema "$hand" --input "$tmp/rows.json"
contains out "touching = 0.6" "three fingertips of five are near"
printf '{"fingertips": [0,0,0,0.01,0,0,1,1,1,0,0.02,0,2,0,0], "object_pose": [0,0,0,1,0,0,0], "contact_points": [0,0,0,0,0,0,0,0,0,0,0,0]}' > "$tmp/flat.json"
expect 0 "eval a matrix input given flat" -- "$rv" eval "$grasp" --schema "$hand" --input "$tmp/flat.json"
contains out "touching = 0.6" "the flat form is the same matrix"
printf '{"fingertips": [[0,0],[0,0],[0,0],[0,0],[0,0]], "object_pose": [0,0,0,1,0,0,0], "contact_points": [0,0,0,0,0,0,0,0,0,0,0,0]}' > "$tmp/badrows.json"
expect 2 "eval a matrix of the wrong shape" -- "$rv" eval "$grasp" --schema "$hand" --input "$tmp/badrows.json"
contains err "or of 5 rows of 3" "the shape error names the rows"
printf 'not json' > "$tmp/garbage.json"
expect 2 "eval with malformed JSON" -- "$rv" eval "$ex/box13_revolve_driving.rv" --input "$tmp/garbage.json"
printf '{"observation": [1.5]}' > "$tmp/slice.json"
expect 0 "eval fills named slices and pads nothing silently" -- "$rv" eval "$ex/expert_humanoid.rv" --input <(printf '{"x_velocity": 2.0, "torso_z": 1.4, "action": [0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0]}')
contains out "total = 21.25" "expert humanoid at 2 m/s"
expect 1 "eval of a program with errors" -- "$rv" eval tests/golden/fail/RV1005_unknown_name.rv --input "$tmp/vars.json"
expect 0 "compile --emit llvm" -- "$rv" compile "$ex/box13_revolve_driving.rv"
contains out "define void @reward_step" "LLVM IR"
expect 0 "compile --emit asm --opt O0" -- "$rv" compile "$ex/box15_revolve_humanoid.rv" --emit asm --opt O0
contains out "reward_step:" "assembly"

# reference commands
expect 0 "explain a code" -- "$rv" explain rv1005
contains out "RV1005 (error): unknown name" "explain text"
expect 2 "explain an unknown code" -- "$rv" explain RV9999
expect 0 "explain lists codes" -- "$rv" explain
contains out "RV3001" "code list"
expect 0 "envs" -- "$rv" envs
contains out "humanoid" "env list"
expect 0 "envs show" -- "$rv" envs show driving
contains out "action_list" "schema listing"
expect 2 "envs show unknown" -- "$rv" envs show nowhere
expect 0 "builtins" -- "$rv" builtins
contains out "clip(x, lo, hi)" "builtin card"

if [ "$fails" -ne 0 ]; then
  echo "$fails CLI test(s) failed"
  exit 1
fi
echo "all CLI tests passed"
