"""The test of `revolvec import`: Python rewards in, reward programs out.

Every file under tests/data/python_rewards/ (the paper's boxes 13-18 and the
style set) says in its header what it runs against and what should happen:

    # task: driving
    # expect: ok                  (translates, and computes what Python does)
    # expect: RV6004 at 17        (fails with this code on this line)

A file that translates is imported through the CLI, then the original
function and the program (`revolvec eval`) are run on the same random
inputs: a mixture of small and large values and the numeric constants of
the file itself (so branch boundaries such as `speed < 4.5` are hit
exactly). Totals and components must agree to 1e-12, relative to the larger
magnitude and absolute below 1 (the two sides call different exp/log
implementations and may add in another order, so bit equality is not the
claim; NaN must meet NaN and an infinity the same infinity). Torch rewards
get float64 tensors.

tests/golden/fail/RV6*.py are imported too, and the text the CLI prints
must equal the .err next to them (REVOLVEC_UPDATE_GOLDEN=1 rewrites them).

Run: /usr/bin/python3 tests/python/test_import.py --revolvec build/cli/revolvec
"""
import argparse
import ast
import importlib.util
import json
import math
import os
import random
import re
import subprocess
import sys
import tempfile
import tomllib
import warnings
import zlib
from concurrent.futures import ThreadPoolExecutor

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DATA = os.path.join(ROOT, "tests", "data", "python_rewards")
GOLDEN = os.path.join(ROOT, "tests", "golden")
SAMPLES = 150
TOLERANCE = 1e-12


def header(path):
    text = open(path, encoding="utf-8").read()
    task = re.search(r"^# task: (\S+)", text, re.M)
    expect = re.search(r"^# expect: (ok|(RV\d{4}) at (\d+))", text, re.M)
    if not task or not expect:
        raise SystemExit(f"{path}: needs `# task:` and `# expect:` lines")
    if expect.group(1) == "ok":
        return task.group(1), None, None
    return task.group(1), expect.group(2), int(expect.group(3))


def load_schema(task):
    with open(os.path.join(ROOT, "envs", task, "schema.toml"), "rb") as f:
        desc = tomllib.load(f)
    base = {v["name"]: v["type"] for v in desc["variable"]}
    slices = {s["name"]: s for s in desc.get("slice", [])}
    return base, slices


def shape_of(type_text):
    m = re.fullmatch(r"(float|int|bool)(?:\[(\d+)(?:,\s*(\d+))?\])?", type_text.replace(" ", ""))
    return m.group(1), tuple(int(g) for g in m.groups()[1:] if g)


def file_constants(path):
    values = set()
    for node in ast.walk(ast.parse(open(path, encoding="utf-8").read())):
        if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)) and not isinstance(node.value, bool):
            values.add(float(node.value))
    return sorted(values)


def draw_float(rng, constants, rate):
    r = rng.random()
    if constants and r < rate:
        c = rng.choice(constants)
        return rng.choice([c, -c, c + 1e-9, c - 1e-9])
    return rng.uniform(-2.0, 2.0) if r < 0.7 else rng.uniform(-20.0, 20.0)


def draw(rng, type_text, constants):
    base, shape = shape_of(type_text)
    if base == "bool":
        return rng.random() < 0.5
    if base == "int":
        return rng.choice([0, 1, rng.randint(0, 1000)])
    if not shape:
        return draw_float(rng, constants, 0.35)
    n = math.prod(shape)
    flat = [draw_float(rng, constants, 0.1) for _ in range(n)]
    if rng.random() < 0.1:
        flat = [flat[0]] * n  # equal elements: std 0, norms of repeated values
    return flat


def python_arguments(values, slices, params, torch_style):
    import numpy as np
    args = {}
    for p in params:
        if p in values:
            v = values[p]
        elif p in slices:
            s = slices[p]
            whole = values[s["of"]]
            v = whole[s["index"]] if "index" in s else whole[s["start"]:s["stop"]]
        else:
            continue
        if isinstance(v, list):
            v = np.array(v, dtype=np.float64)
        is_int = isinstance(v, int) and not isinstance(v, bool)
        if torch_style and not is_int:
            import torch
            v = torch.tensor(v, dtype=torch.bool if isinstance(v, bool) else torch.float64)
        args[p] = v
    return args


def load_function(path):
    spec = importlib.util.spec_from_file_location("reward_under_test", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    fn = getattr(module, "compute_reward", None)
    if fn is None:
        fns = [v for k, v in vars(module).items() if callable(v) and getattr(v, "__module__", "") == module.__name__]
        fn = fns[-1]
    return fn


def parameters(path):
    """The reward function's parameter names (jit-scripted functions hide them)."""
    defs = [n for n in ast.parse(open(path, encoding="utf-8").read()).body if isinstance(n, ast.FunctionDef)]
    fn = next((d for d in defs if d.name == "compute_reward"), defs[-1])
    return [a.arg for a in fn.args.args]


def call_python(fn, args):
    import numpy as np
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore")
        out = fn(**args)
    total, comps = (out if isinstance(out, tuple) else (out, {}))
    return float(total), {k: float(v) for k, v in comps.items()}


def rv_number(x):
    return float(x)  # numbers, or the strings "nan", "inf" and "-inf"


def component(rv, key):
    """A component by its Python key (`_term` is added to a key that names an input)."""
    comps = rv["components"]
    return comps[key] if key in comps else comps.get(key + "_term", "nan")


def close(a, b):
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    if math.isinf(a) or math.isinf(b):
        return a == b
    return abs(a - b) <= TOLERANCE * max(1.0, abs(a), abs(b))


def run(cmd, cwd=None, env=None):
    return subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=120)


def compare_file(path, task, revolvec, out_rv):
    """Compares the program imported from `path` with the Python on random inputs."""
    if not os.path.exists(out_rv):
        return "the import wrote no program"
    fn = load_function(path)
    params = parameters(path)
    base, slices = load_schema(task)
    rng = random.Random(zlib.crc32(os.path.basename(path).encode()))
    constants = file_constants(path)
    torch_style = "import torch" in open(path, encoding="utf-8").read()
    inputs, expected = [], []
    for _ in range(SAMPLES):
        values = {name: draw(rng, t, constants) for name, t in base.items()}
        try:
            expected.append(call_python(fn, python_arguments(values, slices, params, torch_style)))
        except (ArithmeticError, ValueError):
            continue  # Python raises where the program gives inf or NaN (math.exp overflow, log of 0)
        inputs.append(values)
    inputs_path = out_rv[:-3] + ".inputs.jsonl"
    with open(inputs_path, "w") as f:
        for values in inputs:
            f.write(json.dumps(values) + "\n")
    r = run([revolvec, "eval", out_rv, "--task", task, "--input", inputs_path, "--format", "json"])
    if r.returncode != 0:
        return f"eval failed:\n{r.stderr}"
    got = [json.loads(line) for line in r.stdout.splitlines() if line.strip()]
    for k, (py, rv) in enumerate(zip(expected, got)):
        pairs = [("total", py[0], rv_number(rv["total"]))]
        pairs += [(name, value, rv_number(component(rv, name))) for name, value in py[1].items()]
        for name, a, b in pairs:
            if not close(a, b):
                return f"sample {k}: {name} is {a!r} in Python and {b!r} in the program; inputs {json.dumps(inputs[k])[:400]}"
    if len(got) != len(expected) or len(expected) < SAMPLES // 2:
        return f"only {len(got)} of {len(expected)} samples compared"
    return None


def check_failure(path, code, line, stderr):
    pattern = re.compile(rf"^{re.escape(path)}:{line}:\d+: error\[{code}\]", re.M)
    if not pattern.search(stderr) or f"{path}: " not in stderr:
        return f"expected error[{code}] at line {line}, got:\n{stderr}"
    return None


def per_file_output(stderr, paths):
    """Splits the text of one `import` of several files into each file's part."""
    parts, current = {}, []
    for line in stderr.splitlines(keepends=True):
        current.append(line)
        owner = next((p for p in paths if line.startswith(p + ": ")), None)
        if owner:
            parts[owner] = "".join(current)
            current = []
    return parts


def import_group(revolvec, task, paths, out_dir=None, cwd=None):
    """One `revolvec import` of every file of a task (the CLI's start-up is the cost)."""
    cmd = [revolvec, "import", *paths, "--task", task] + (["-o", out_dir] if out_dir else [])
    r = run(cmd, cwd=cwd, env=dict(os.environ, NO_COLOR="1"))
    return r.returncode, per_file_output(r.stderr, paths), r.stderr


def check_goldens(revolvec, pool):
    """tests/golden/fail/RV6*.py against their .err, imported a task at a time."""
    names = sorted(n for n in os.listdir(os.path.join(GOLDEN, "fail")) if n.startswith("RV6") and n.endswith(".py"))
    by_task = {}
    for name in names:
        by_task.setdefault(header(os.path.join(GOLDEN, "fail", name))[0], []).append(os.path.join("fail", name))
    results = {}
    outputs = pool.map(lambda task: import_group(revolvec, task, by_task[task], cwd=GOLDEN), by_task)
    for (task, paths), (status, parts, _) in zip(by_task.items(), outputs):
        for path in paths:
            results[path] = golden_problem(path, parts.get(path, ""), status)
    return [(p, results[p]) for p in sorted(results)]


def golden_problem(path, actual, status):
    expected_path = os.path.join(GOLDEN, path[:-3] + ".err")
    if os.environ.get("REVOLVEC_UPDATE_GOLDEN"):
        with open(expected_path, "w") as f:
            f.write(actual)
        return None
    if not os.path.exists(expected_path):
        return f"missing {expected_path}"
    expected = open(expected_path).read()
    if status != 1 or actual != expected:
        return f"exit {status}\n--- expected\n{expected}--- actual\n{actual}"
    return None


def check_cli_errors(revolvec, tmp):
    """Exit codes of the usage and I/O errors."""
    problems = []
    sample = os.path.join(DATA, "paper", "box15_humanoid_revolve.py")
    r = run([revolvec, "import", os.path.join(tmp, "missing.py")])
    if r.returncode != 2 or "cannot read" not in r.stderr:
        problems.append(f"missing file: exit {r.returncode}, {r.stderr}")
    r = run([revolvec, "import", sample], env=dict(os.environ, REVOLVEC_PYTHON="/nonexistent/python3"))
    if r.returncode != 2 or "cannot run Python (/nonexistent/python3)" not in r.stderr:
        problems.append(f"missing python: exit {r.returncode}, {r.stderr}")
    r = run([revolvec, "import", sample])  # no --task: the schema declaring every parameter
    if r.returncode != 0 or "for humanoid(" not in r.stdout:
        problems.append(f"no --task: exit {r.returncode}, {r.stderr}")
    return problems


def reward_files():
    for group in ("paper", "styles"):
        folder = os.path.join(DATA, group)
        for name in sorted(os.listdir(folder)):
            if name.endswith(".py"):
                path = os.path.join(folder, name)
                task, code, line = header(path)
                yield {"group": group, "name": name, "path": path, "task": task, "code": code, "line": line}


def import_all(files, revolvec, tmp, pool):
    """Imports every file (one call per task and expectation); notes each file's part."""
    groups = {}
    for f in files:
        groups.setdefault((f["task"], f["code"] is None), []).append(f)

    def one_group(key):
        task, translates = key
        out_dir = os.path.join(tmp, task) if translates else None
        if out_dir:
            os.makedirs(out_dir, exist_ok=True)
        return out_dir, import_group(revolvec, task, [f["path"] for f in groups[key]], out_dir)

    for key, (out_dir, (status, parts, whole)) in zip(groups, pool.map(one_group, groups)):
        for f in groups[key]:
            f["stderr"] = parts.get(f["path"], whole)
            f["status"] = status
            if out_dir:
                f["rv"] = os.path.join(out_dir, re.sub(r"\W", "_", f["name"][:-3]) + ".rv")


def check_reward_file(f, revolvec):
    if f["code"] is None:
        problem = compare_file(f["path"], f["task"], revolvec, f["rv"])
        return problem and problem + "\n" + f["stderr"]
    return check_failure(f["path"], f["code"], f["line"], f["stderr"])


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--revolvec", default=os.path.join(ROOT, "build", "cli", "revolvec"))
    parser.add_argument("--jobs", type=int, default=4, help="evaluations run at a time")
    args = parser.parse_args()
    failures, counts = [], {}
    with tempfile.TemporaryDirectory() as tmp, ThreadPoolExecutor(args.jobs) as pool:
        files = list(reward_files())
        import_all(files, args.revolvec, tmp, pool)
        results = list(pool.map(lambda f: check_reward_file(f, args.revolvec), files))
        for f, problem in zip(files, results):
            counts.setdefault(f["group"], [0, 0])[0 if f["code"] is None else 1] += 1
            print(f"{'FAIL' if problem else 'ok  '} {f['group']}/{f['name']}" + (f" ({f['code']})" if f["code"] else ""))
            if problem:
                failures.append(f"{f['group']}/{f['name']}: {problem}")
        for path, problem in check_goldens(args.revolvec, pool):
            print(f"{'FAIL' if problem else 'ok  '} golden/{path}")
            if problem:
                failures.append(f"golden/{path}: {problem}")
        failures += check_cli_errors(args.revolvec, tmp)
    for group, (ok, bad) in counts.items():
        print(f"{group}: {ok} of {ok + bad} files translate and match Python; {bad} fail as expected")
    for f in failures:
        print("\nFAILED " + f)
    print("FAILED" if failures else "PASSED")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
