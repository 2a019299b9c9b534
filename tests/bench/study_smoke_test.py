#!/usr/bin/env python3
"""The fitness study's smoke run (bench/study.py --smoke): every method runs
end to end with real trainings at tiny budgets, and the table, the plot and
study.json hold what they should. The numbers mean nothing at this budget;
what is checked is that each is there and consistent. Usage:
  study_smoke_test.py BUILD_DIR"""
import json
import os
import sqlite3
import subprocess
import sys

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
build = os.path.abspath(sys.argv[1])
out = os.path.join(build, "tests", "study_smoke")
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAILED:", what)


subprocess.run(["rm", "-rf", out], check=True)
cmd = [sys.executable, os.path.join(root, "bench", "study.py"), "--smoke", "--build", build, "--out", out]
r = subprocess.run(cmd, capture_output=True, text=True)
print(r.stdout[-3000:], r.stderr[-3000:])
check(r.returncode == 0, f"study.py --smoke exited {r.returncode}")
study = json.load(open(os.path.join(out, "study.json")))
rows = {row["method"]: row for row in study["rows"]}
expected = ["revolve", "eureka", "mutation-only", "crossover-only", "revolve+replay", "revolve+replay+weights", "expert"]
check(list(rows) == expected, f"one row per method: {list(rows)}")
for m, row in rows.items():
    f = row.get("final")
    check(f is not None and 0 <= f[0] <= 1 and f[1] <= f[0] <= f[2], f"{m}: a re-evaluated mean inside its interval: {f}")
    check(len(row["per_seed"]) == 2, f"{m}: both run seeds")
steps = {m: rows[m]["steps"] for m in expected[:-1]}
check(len(set(steps.values())) == 1, f"equal environment steps per run: {steps}")
for m in ("revolve+replay", "revolve+replay+weights"):
    check(rows[m]["warm_children_measured"] > 0, f"{m}: warm children measured against cold trainings")
    con = sqlite3.connect(os.path.join(out, "runs", f"loop-{m}-1", "run.db"))
    warm = con.execute("SELECT COUNT(*) FROM individuals WHERE warm_from != '[]'").fetchone()[0]
    con.close()
    check(warm > 0, f"{m}: its children were warm-started")
    # the warm runs buy more generations with the cold runs' steps
    check(len(rows[m]["per_seed"]["1"]["curve"]) > len(rows["revolve"]["per_seed"]["1"]["curve"]), f"{m}: more generations")
table = open(os.path.join(out, "table.md")).read()
for m in expected:
    check(f"| loop | {m} |" in table, f"table row for {m}")
svg = open(os.path.join(out, "best_fitness.svg")).read()
check(svg.count("<polyline") == 6, "one curve per search method in the plot")
# a second call resumes: it trains nothing again and writes the same table
before = os.path.getmtime(os.path.join(out, "expert", "loop-1-0", "result.json"))
r2 = subprocess.run(cmd, capture_output=True, text=True)
check(r2.returncode == 0, "the second call")
check(os.path.getmtime(os.path.join(out, "expert", "loop-1-0", "result.json")) == before, "nothing trained twice")
check(open(os.path.join(out, "table.md")).read() == table, "the same table")
print("study smoke:", "ok" if not failures else f"{len(failures)} failures")
sys.exit(1 if failures else 0)
