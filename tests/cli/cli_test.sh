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
