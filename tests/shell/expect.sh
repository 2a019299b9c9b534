# Shared by the command-line tests that drive whole runs (sourced, not run):
# `expect CODE PATTERN -- command...` runs a command, and counts a pass when
# it exits with CODE and its output (stdout and stderr) matches PATTERN;
# otherwise it prints the output and counts a failure. The caller reports
# `$fails` and `$passes` at the end.
fails=0; passes=0
expect() {
  local want="$1" pattern="$2"; shift 3
  set +e; out="$("$@" 2>&1)"; code=$?; set -e
  if [ "$code" != "$want" ] || ! grep -q -- "$pattern" <<<"$out"; then
    echo "FAIL: $* -> exit $code (want $want), output:"; echo "$out" | head -20; fails=$((fails + 1))
  else
    passes=$((passes + 1))
  fi
}
