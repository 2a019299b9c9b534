#!/usr/bin/python3
"""The `python_export` test: `revolvec export` output against the JIT.

rv_export_corpus (tests/export/export_corpus.cpp) writes every program's
exported numpy, torch and plain-Python code, random inputs and the JIT's
outputs. This script runs each exported function on the same inputs and
compares, in two ways:

1. exact: numpy's and torch's transcendental functions (exp, log, sin,
   pow, ...) replaced by glibc's libm through ctypes, the library the JIT
   calls. Every output of every program, every flavour, must then equal the
   JIT's bit for bit (two NaNs count as equal): this checks the translation
   itself -- operation order, helpers, shapes, int64 and NaN semantics.
2. library: the real numpy and torch functions. The probe programs (one
   library function each, 3,000 inputs over its range) measure each
   function's distance from libm in ulp; ALLOWED_ULP below is the
   tolerance per function and flavour, and a probe beyond it fails. On the
   other programs an output may differ only when the program calls a
   function with a non-zero tolerance in that flavour (a last-bit
   difference can grow through later operations, or flip a comparison);
   the differences are counted and reported, not bounded.

The plain-Python flavour uses `math`, which is glibc's libm too, so it has
no tolerance anywhere: it must agree bit for bit in both ways.

It also runs a few `revolvec export` command lines (exit codes, -o).
Run by ctest (tests/CMakeLists.txt) with /usr/bin/python3, which has numpy
and torch.
"""
import argparse
import ctypes
import json
import math
import os
import re
import subprocess
import sys
import time

import numpy as np
import torch

FLAVOURS = ("numpy", "torch", "python")

# Largest ulp distance from libm allowed per built-in and flavour in
# library mode; a built-in not listed must agree bit for bit. The probes
# measure the worst case on 3,000 inputs each (docs/export.md has the
# numbers: at most 3 ulp); the tolerance is 4 ulp, the batch JIT's own bound
# against scalar libm, so another CPU's numpy or torch kernels may differ
# a little from the ones measured. Built-ins the exporter writes as helpers
# over exact operations (min, max, clip, sign, relu, %, //, floor, ceil,
# round, sqrt, abs, the reductions) are exact in every flavour.
INEXACT = ["exp", "expm1", "log", "log1p", "log2", "log10", "tanh", "sigmoid", "softplus",
           "sin", "cos", "tan", "asin", "acos", "atan", "sinh", "cosh", "pow", "atan2"]
ALLOWED_ULP = {
    "numpy": {f: 4 for f in INEXACT},
    "torch": {**{f: 4 for f in INEXACT}, "hypot": 4},
    # CPython computes math.hypot itself instead of calling libm's hypot.
    "python": {"hypot": 2},
}

LIBM = ctypes.CDLL("libm.so.6")


def libm_function(name, arity):
    fn = getattr(LIBM, name)
    fn.restype = ctypes.c_double
    fn.argtypes = [ctypes.c_double] * arity
    return np.vectorize(fn, otypes=[np.float64])


LIBM_NAMES = {  # numpy name, torch name, libm name, arity
    "exp": ("exp", "exp", 1), "expm1": ("expm1", "expm1", 1), "log": ("log", "log", 1),
    "log1p": ("log1p", "log1p", 1), "log2": ("log2", "log2", 1), "log10": ("log10", "log10", 1),
    "sin": ("sin", "sin", 1), "cos": ("cos", "cos", 1), "tan": ("tan", "tan", 1),
    "arcsin": ("asin", "asin", 1), "arccos": ("acos", "acos", 1), "arctan": ("atan", "atan", 1),
    "sinh": ("sinh", "sinh", 1), "cosh": ("cosh", "cosh", 1), "tanh": ("tanh", "tanh", 1),
    "arctan2": ("atan2", "atan2", 2), "hypot": ("hypot", "hypot", 2), "power": ("pow", "pow", 2),
}


class ExactNumpy:
    """numpy with its transcendental functions replaced by libm's."""

    def __init__(self):
        for np_name, (_, c_name, arity) in LIBM_NAMES.items():
            setattr(self, np_name, libm_function(c_name, arity))

    def __getattr__(self, name):
        return getattr(np, name)


class ExactTorch:
    """torch with its transcendental functions replaced by libm's."""

    def __init__(self):
        for _, (t_name, c_name, arity) in LIBM_NAMES.items():
            fn = libm_function(c_name, arity)
            setattr(self, t_name, self._wrap(fn))

    @staticmethod
    def _wrap(fn):
        def call(*args):
            arrays = [torch.as_tensor(a, dtype=torch.float64).numpy() for a in args]
            return torch.from_numpy(np.asarray(fn(*arrays), dtype=np.float64))
        return call

    def __getattr__(self, name):
        return getattr(torch, name)


class ExactMath:
    """math with hypot from libm (CPython computes its own; every other math function is libm's)."""

    def __init__(self):
        fn = getattr(LIBM, "hypot")
        fn.restype = ctypes.c_double
        fn.argtypes = [ctypes.c_double] * 2
        self.hypot = fn

    def __getattr__(self, name):
        return getattr(math, name)


def as_doubles(bits):
    return np.array(bits, dtype=np.uint64).view(np.float64)


def ulp(a, b):
    """ulp distance of two doubles; 0 for equal bits or two NaNs, huge for NaN vs number or signs."""
    if (a != a and b != b) or np.float64(a).view(np.uint64) == np.float64(b).view(np.uint64):
        return 0
    if a != a or b != b or np.signbit(a) != np.signbit(b):
        return 2**63
    x, y = int(np.float64(a).view(np.int64)), int(np.float64(b).view(np.int64))
    return abs(x - y)


def load_function(code, flavour, exact):
    namespace = {"__name__": "exported"}
    exec(compile(code, "<exported " + flavour + ">", "exec"), namespace)
    if exact and flavour == "numpy":
        namespace["np"] = ExactNumpy()
    if exact and flavour == "torch":
        namespace["torch"] = ExactTorch()
    if exact and flavour == "python":
        namespace["math"] = ExactMath()
    name = re.findall(r"^def ([A-Za-z]\w*)\(", code, re.M)[-1]
    return namespace[name]


def batch_arguments(program, slots, flavour):
    args = []
    for p in program["params"]:
        column = slots[:, p["slot"]:p["slot"] + p["width"]]
        if not p["vector"]:
            column = column[:, 0]
        elif p["rows"]:
            column = column.reshape(len(slots), p["rows"], p["width"] // p["rows"])
        column = np.ascontiguousarray(column)
        args.append(torch.from_numpy(column) if flavour == "torch" else column)
    return args


def scalar_arguments(program, row):
    args = []
    for p in program["params"]:
        values = [float(x) for x in row[p["slot"]:p["slot"] + p["width"]]]
        if not p["vector"]:
            args.append(values[0])
        elif p["rows"]:
            cols = p["width"] // p["rows"]
            args.append([values[r * cols:(r + 1) * cols] for r in range(p["rows"])])
        else:
            args.append(values)
    return args


def run(program, flavour, exact):
    """The exported function's outputs, an array (inputs x outputs)."""
    fn = load_function(program["code"][flavour], flavour, exact)
    slots = np.stack([as_doubles(s) for s in program["inputs"]])
    names = program["output_names"][1:]
    if flavour == "python":
        rows = []
        for row in slots:
            total, parts = fn(*scalar_arguments(program, row))
            assert list(parts) == names, (list(parts), names)
            rows.append([total] + [parts[n] for n in names])
        return np.array(rows, dtype=np.float64)
    args = batch_arguments(program, slots, flavour)
    if not args:
        total, parts = fn(batch_size=len(slots))
    else:
        total, parts = fn(*args)
    assert list(parts) == names, (list(parts), names)
    columns = [total] + [parts[n] for n in names]
    columns = [c.numpy() if isinstance(c, torch.Tensor) else c for c in columns]
    for c in columns:
        assert c.shape == (len(slots),) and c.dtype == np.float64, (c.shape, c.dtype)
    return np.stack(columns, axis=1)


def worst_ulp(program, got):
    want = np.stack([as_doubles(o) for o in program["outputs"]])
    worst, where = 0, None
    for i in range(want.shape[0]):
        for k in range(want.shape[1]):
            d = ulp(want[i, k], got[i, k])
            if d > worst:
                worst, where = d, (i, k, want[i, k], got[i, k])
    return worst, where


def describe(program, flavour, where, note=""):
    i, k, want, got = where
    return (f"{program['origin']} [{flavour}] input {i} output {program['output_names'][k]}: "
            f"JIT {want!r}, exported {got!r} {note}\n{program['source']}")


def library_functions(program):
    return set(program["functions"])


class Report:
    def __init__(self):
        self.failures = []
        self.probe_ulp = {f: {} for f in FLAVOURS}
        self.differing = {f: 0 for f in FLAVOURS}
        self.compared = {f: 0 for f in FLAVOURS}

    def fail(self, message):
        self.failures.append(message)
        if len(self.failures) <= 10:
            print("FAIL:", message, file=sys.stderr)


IMPORTS = {"numpy": {"import math", "import numpy as np"}, "torch": {"import math", "import torch"},
           "python": {"import math"}}


def check_exact(programs, report):
    for program in programs:
        for flavour in FLAVOURS:
            imports = set(re.findall(r"^(?:import|from) .*$", program["code"][flavour], re.M))
            if imports != IMPORTS[flavour]:
                report.fail(f"{program['origin']} [{flavour}] imports {sorted(imports)}")
            try:
                got = run(program, flavour, exact=True)
            except Exception as e:  # a crash of exported code is a failure like a wrong value
                report.fail(f"{program['origin']} [{flavour}] raised {type(e).__name__}: {e}\n"
                            + program["code"][flavour])
                continue
            worst, where = worst_ulp(program, got)
            if worst:
                report.fail(describe(program, flavour, where, "(exact mode)"))


def check_library(programs, report):
    for program in programs:
        for flavour in FLAVOURS:
            try:
                got = run(program, flavour, exact=False)
            except Exception as e:
                report.fail(f"{program['origin']} [{flavour}] raised {type(e).__name__}: {e}")
                continue
            worst, where = worst_ulp(program, got)
            report.compared[flavour] += 1
            if "probe" in program:
                functions = library_functions(program)
                report.probe_ulp[flavour][program["probe"]] = worst
                allowed = max([ALLOWED_ULP[flavour].get(f, 0) for f in functions] + [0])
                if worst > allowed:
                    report.fail(describe(program, flavour, where, f"({worst} ulp, allowed {allowed})"))
                continue
            if not worst:
                continue
            tolerant = [f for f in library_functions(program) if ALLOWED_ULP[flavour].get(f, 0)]
            if tolerant:
                report.differing[flavour] += 1
            else:
                report.fail(describe(program, flavour, where, "(no inexact function to blame)"))


def check_cli(revolvec, source_dir, work_dir, report):
    good = os.path.join(source_dir, "envs", "driving", "expert.rv")
    bad = os.path.join(work_dir, "bad.rv")
    with open(bad, "w") as f:
        f.write("reward bad for driving(speed: float) {\n    component c = speed + true\n}\n")

    def cli(*args):
        return subprocess.run([revolvec, "export", *args], capture_output=True, text=True)

    r = cli(good, "--to", "fortran")
    if r.returncode != 2 or "--to must be numpy, torch or python" not in r.stderr:
        report.fail(f"bad --to: exit {r.returncode}, stderr {r.stderr!r}")
    r = cli(good)
    if r.returncode != 2:
        report.fail(f"missing --to: exit {r.returncode}")
    r = cli(bad, "--to", "numpy")
    if r.returncode != 1 or "error[RV2001]" not in r.stderr or r.stdout:
        report.fail(f"program with errors: exit {r.returncode}, stderr {r.stderr!r}")
    out = os.path.join(work_dir, "expert_driving.py")
    r = cli(good, "--to", "torch", "-o", out)
    stdout = cli(good, "--to", "torch").stdout
    if r.returncode != 0 or r.stdout or not os.path.exists(out) or open(out).read() != stdout:
        report.fail(f"-o: exit {r.returncode}, file written: {os.path.exists(out)}")
    r = cli(os.path.join(work_dir, "missing.rv"), "--to", "python")
    if r.returncode != 2:
        report.fail(f"missing file: exit {r.returncode}")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--corpus-tool", required=True)
    parser.add_argument("--revolvec", required=True)
    parser.add_argument("--source-dir", required=True)
    parser.add_argument("--work-dir", required=True)
    parser.add_argument("--programs", type=int, default=1000)
    args = parser.parse_args()
    os.makedirs(args.work_dir, exist_ok=True)
    start = time.time()
    corpus = os.path.join(args.work_dir, "corpus.json")
    subprocess.run([args.corpus_tool, args.source_dir, corpus, str(args.programs)], check=True, cwd=args.source_dir)
    with open(corpus) as f:
        programs = json.load(f)["programs"]
    report = Report()
    log = os.path.join(args.work_dir, "failures.txt")
    if os.path.exists(log):
        os.remove(log)
    phases = []
    for name, phase in (("cli", lambda: check_cli(args.revolvec, args.source_dir, args.work_dir, report)),
                        ("exact", lambda: check_exact(programs, report)),
                        ("library", lambda: check_library(programs, report))):
        begin = time.time()
        phase()
        phases.append(f"{name} {time.time() - begin:.1f} s")
    inputs = sum(len(p["inputs"]) for p in programs)
    print(f"{len(programs)} programs ({sum('probe' in p for p in programs)} probes), {inputs} inputs, "
          f"3 flavours, {time.time() - start:.1f} s ({', '.join(phases)})")
    for flavour in FLAVOURS:
        probes = ", ".join(f"{k}: {v if v < 2**63 else 'mismatch'}" for k, v in sorted(report.probe_ulp[flavour].items()) if v)
        print(f"{flavour}: worst ulp per probe (others 0): {probes or 'none'}; "
              f"{report.differing[flavour]} of {report.compared[flavour]} programs differ in library mode "
              "through an inexact function")
    if report.failures:
        with open(log, "w") as f:
            f.write("\n\n".join(report.failures))
        print(f"{len(report.failures)} failures, all in {log}", file=sys.stderr)
        return 1
    print("ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
