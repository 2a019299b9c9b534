#!/usr/bin/env bash
# The Python package as a user gets it: `import revolvec` from the build
# tree, and from a prefix after `cmake --install`.
# Usage: install_test.sh PYTHON BUILD_DIR WORK_DIR
set -euo pipefail
python="$1" build="$2" work="$3"
rm -rf "$work" && mkdir -p "$work"

(cd "$build/python" && "$python" -c "import revolvec; print('build tree:', revolvec.__file__)")

cmake --install "$build" --prefix "$work/prefix" >"$work/install.log"
site="$(find "$work/prefix" -type d -name site-packages | head -1)"
[ -f "$site/revolvec/__init__.py" ] || { echo "install: no revolvec package under $work/prefix"; exit 1; }
cd "$work"
PYTHONPATH="$site" "$python" - <<'PY'
import revolvec
assert revolvec.__file__.startswith(__import__("os").getcwd()), revolvec.__file__
reward = revolvec.compile("reward r for pendulum(pole_angle: float) {\n    component up = 1.0 - abs(pole_angle)\n}\n")
assert reward({"pole_angle": 0.25}) == (0.75, {"up": 0.75})
print("installed:", revolvec.__file__)
PY
