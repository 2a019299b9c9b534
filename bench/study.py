#!/usr/bin/env python3
"""The fitness study (docs/evolution.md, "The study"): search strategies and
the warm start compared at equal training compute, counted in environment
steps, each run's best re-evaluated on fresh seeds.

For every task and run seed it runs `revolvec evolve` for each method
(revolve, eureka, mutation-only, crossover-only, and revolve warm-started
from "replay" and from "replay+weights"), trains the expert reward alone on
the re-evaluation's number of seeds, and, for warm children, trains the same
program cold on the same seed to see how many steps the warm child needed to
reach the cold fitness. Then it writes, into OUT:

  table.md        final re-evaluated best per method: mean and 90% bootstrap
                  interval over run seeds, the in-run best beside it, steps,
                  evaluations per CPU-hour, warm steps-to-cold-fitness
  best_fitness.svg best-so-far by generation against cumulative environment steps
  study.json      every number the table and the plot are made of

Runs are resumed, not repeated, when OUT already holds them. Standard library
only (sqlite3, json, subprocess); the trainings are real `revolvec train` runs.

  bench/study.py --out build/study                      # the documented study
  bench/study.py --smoke --out build/study-smoke        # a couple of minutes: every row, tiny budgets
"""
import argparse
import concurrent.futures
import json
import math
import os
import random
import sqlite3
import statistics
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
COLD = ["revolve", "eureka", "mutation-only", "crossover-only"]
WARM = {"revolve+replay": "replay", "revolve+replay+weights": "replay+weights"}
METHODS = COLD + list(WARM) + ["expert"]
LEVEL = 0.9  # the interval's coverage, as evolution/algorithm/interval.h uses


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", default=os.path.join(ROOT, "build", "study"))
    p.add_argument("--build", default=os.environ.get("REVOLVEC_BUILD_DIR", os.path.join(ROOT, "build")))
    p.add_argument("--tasks", nargs="+", default=["loop", "pendulum"])
    p.add_argument("--seeds", nargs="+", type=int, default=[1, 2, 3, 4, 5])
    p.add_argument("--methods", nargs="+", default=METHODS, choices=METHODS)
    p.add_argument("--steps", type=int, default=20000, help="environment steps of a cold training")
    p.add_argument("--generations", type=int, default=4, help="generations of a cold run (the warm runs get the same steps)")
    p.add_argument("--individuals", type=int, default=6)
    p.add_argument("--final-top-k", type=int, default=2)
    p.add_argument("--final-seeds", type=int, default=3)
    p.add_argument("--reference-children", type=int, default=0,
                   help="warm children per warm run also trained cold (0: all of them)")
    p.add_argument("--jobs", type=int, default=2, help="runs at once (each trains one at a time)")
    p.add_argument("--set", action="append", default=[], help="more run settings, key=value")
    p.add_argument("--train-set", action="append", default=[], help="trainer settings, key=value (e.g. sac.hidden=[64,64])")
    p.add_argument("--smoke", action="store_true", help="tiny budgets on the loop task, two seeds: a check that it all runs")
    p.add_argument("--report-only", action="store_true", help="only rebuild the table and the plot from OUT")
    a = p.parse_args(argv)
    if a.smoke:
        a.tasks, a.seeds, a.steps, a.generations, a.individuals = ["loop"], [1, 2], 400, 2, 3
        a.final_top_k, a.final_seeds, a.reference_children = 1, 2, 2
        a.train_set += ["eval_episodes=2", "log_every=50", "dqn.learning_starts=100"]
    a.out = os.path.abspath(a.out)
    a.revolvec = os.path.join(a.build, "cli", "revolvec")
    if not os.access(a.revolvec, os.X_OK):
        sys.exit(f"study: build revolvec first ({a.revolvec} is missing)")
    return a


# --- running -----------------------------------------------------------------

def warm_steps(a):
    return max(1, a.steps // 2)


def generations_of(a, method):
    """Warm runs get the cold runs' environment steps: generation 0 at full
    length, then as many half-length generations as the cold children's steps buy."""
    if method not in WARM:
        return a.generations
    return 1 + math.ceil((a.generations - 1) * a.steps / warm_steps(a))


def trainer_command(a):
    words = [a.revolvec, "train", "{program}", "--task", "{task}", "--steps", "{steps}", "--seed", "{seed}",
             "--out", "{out}", "--threads", "1"]
    for s in a.train_set:
        words += ["--set", s]
    return "[" + ", ".join(json.dumps(w) for w in words + ["{warm_start}"]) + "]"


def run(argv, log):
    with open(log, "w") as f:
        r = subprocess.run(argv, stdout=f, stderr=subprocess.STDOUT, cwd=ROOT)
    if r.returncode != 0:
        raise RuntimeError(f"{' '.join(argv[:3])} ... failed ({r.returncode}); see {log}")


def evolve(a, task, method, seed):
    d = os.path.join(a.out, "runs", f"{task}-{method}-{seed}")
    if os.path.exists(os.path.join(d, "run.db")):
        return run([a.revolvec, "evolve", "--resume", d, "--plain", "--interval", "60"], d + ".log")
    strategy = "revolve" if method in WARM else method
    sets = [f"run.task={task}", f"run.seed={seed}", f"run.strategy={strategy}",
            f"run.generations={generations_of(a, method)}", f"run.individuals={a.individuals}",
            f"run.final_top_k={a.final_top_k}", f"run.final_evaluation_seeds={a.final_seeds}",
            f"training.steps={a.steps}", "training.slots=1", f"training.command={trainer_command(a)}",
            f"training.warm_start={WARM.get(method, 'none')}", f"training.warm_start_steps={warm_steps(a)}"] + a.set
    argv = [a.revolvec, "evolve", os.path.join(ROOT, "examples", "presets", "quick.toml"), "--run-dir", d, "--plain",
            "--interval", "60"]
    for s in sets:
        argv += ["--set", s]
    os.makedirs(os.path.dirname(d), exist_ok=True)
    run(argv, d + ".log")


def train(a, program, task, steps, seed, out):
    if os.path.exists(os.path.join(out, "result.json")):
        with open(os.path.join(out, "result.json")) as f:
            if json.load(f).get("status") == "ok":
                return
    os.makedirs(out, exist_ok=True)
    argv = [a.revolvec, "train", program, "--task", task, "--steps", str(steps), "--seed", str(seed), "--out", out,
            "--threads", "1"]
    for s in a.train_set:
        argv += ["--set", s]
    run(argv, os.path.join(out, "train.log"))


def expert(a, task, seed):
    for r in range(a.final_seeds):  # the expert alone, on as many seeds as a run's best is re-evaluated on
        train(a, os.path.join(ROOT, "envs", task, "expert.rv"), task, a.steps, 1000 * seed + r,
              os.path.join(a.out, "expert", f"{task}-{seed}-{r}"))


def warm_children(a, task, method, seed):
    d = os.path.join(a.out, "runs", f"{task}-{method}-{seed}")
    con = sqlite3.connect(f"file:{os.path.join(d, 'run.db')}?mode=ro", uri=True)
    rows = con.execute("SELECT id, result FROM individuals WHERE warm_from != '[]' AND result != '' ORDER BY id").fetchall()
    con.close()
    children = [(i, json.loads(r)) for i, r in rows]
    return children[: a.reference_children] if a.reference_children > 0 else children


def cold_references(a, task, method, seed):
    """Each warm child of a run (or the first --reference-children), its program trained cold on its seed."""
    d = os.path.join(a.out, "runs", f"{task}-{method}-{seed}")
    for i, r in warm_children(a, task, method, seed):
        train(a, os.path.join(d, "individuals", str(i), "program.rv"), task, a.steps, r["seed"],
              os.path.join(a.out, "cold", f"{task}-{method}-{seed}-{i}"))


def run_all(a):
    jobs = []
    for task in a.tasks:
        for seed in a.seeds:
            for method in a.methods:
                jobs.append((expert, (a, task, seed)) if method == "expert" else (evolve, (a, task, method, seed)))
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, a.jobs)) as pool:
        for f in [pool.submit(fn, *args) for fn, args in jobs]:
            f.result()
        refs = [pool.submit(cold_references, a, t, m, s) for t in a.tasks for m in a.methods if m in WARM for s in a.seeds]
        for f in refs:
            f.result()


# --- measuring ---------------------------------------------------------------

def bootstrap(values, rng):
    """Mean and the LEVEL percentile-bootstrap interval of the mean."""
    m = statistics.fmean(values)
    if len(values) < 2:
        return m, m, m
    means = sorted(statistics.fmean(rng.choices(values, k=len(values))) for _ in range(2000))
    lo = means[int((1 - LEVEL) / 2 * len(means))]
    hi = means[min(len(means) - 1, int((1 + LEVEL) / 2 * len(means)))]
    return m, lo, hi


def read_run(path):
    con = sqlite3.connect(f"file:{os.path.join(path, 'run.db')}?mode=ro", uri=True)
    inds = con.execute("SELECT id, generation, raw_fitness, result FROM individuals ORDER BY generation, id").fetchall()
    evals = con.execute("SELECT individual, purpose, fitness, dir FROM evaluations WHERE status = 'trained'").fetchall()
    # each training process's wall time, start-up and evaluation included, as the loop logged it
    ends = con.execute("SELECT message FROM events WHERE kind = 'trained'").fetchall()
    con.close()
    process = sum(float(m.rsplit(" in ", 1)[1].split()[0]) for (m,) in ends if not m.startswith("final"))
    steps_by_gen, best_by_gen, wall, trainings = {}, {}, 0.0, 0
    for _, g, fit, result in inds:
        if not result:
            continue
        r = json.loads(result)
        steps_by_gen[g] = steps_by_gen.get(g, 0) + r["steps"]
        wall += r.get("wall_seconds", 0.0)
        trainings += 1
        if fit is not None:
            best_by_gen[g] = max(best_by_gen.get(g, -math.inf), fit)
    gen_of = {i: g for i, g, _, _ in inds}
    final = {}
    for ind, purpose, fit, d in evals:
        if purpose == "final":
            final.setdefault(ind, []).append(fit)
            continue
        with open(os.path.join(d, "result.json")) as f:
            r = json.load(f)
        steps_by_gen[gen_of[ind]] = steps_by_gen.get(gen_of[ind], 0) + r["steps"]
        wall += r.get("wall_seconds", 0.0)
        trainings += 1
    curve, cumulative, best = [], 0, -math.inf
    for g in sorted(steps_by_gen):
        cumulative += steps_by_gen[g]
        best = max(best, best_by_gen.get(g, -math.inf))
        curve.append((cumulative, best))
    reevaluated = max((statistics.fmean(v) for v in final.values()), default=None)
    return {"curve": curve, "in_run_best": best, "final_best": reevaluated, "steps": cumulative,
            "trainings": trainings, "training_seconds": wall, "cpu_seconds": process}


def curve_rows(path):
    with open(path) as f:
        return [line.strip().split(",") for line in f][1:]


def first_step_reaching(curve_path, target):
    for row in curve_rows(curve_path):
        if float(row[5]) >= target:  # the curve's fitness: mean of the last ten training episodes
            return int(row[0])
    return None


def warm_ratios(a, task, method):
    """Per warm child: steps it needed to reach the training fitness its program
    reached cold at the end of a cold training, as a share of the cold steps
    (None: not reached), and its evaluated fitness beside the cold training's."""
    out, pairs = [], []
    for seed in a.seeds:
        more_out, more_pairs = warm_ratios_of_run(a, task, method, seed)
        out += more_out
        pairs += more_pairs
    return out, pairs


def warm_ratios_of_run(a, task, method, seed):
    out, pairs = [], []
    d = os.path.join(a.out, "runs", f"{task}-{method}-{seed}")
    con = sqlite3.connect(f"file:{os.path.join(d, 'run.db')}?mode=ro", uri=True)
    dirs = dict(con.execute("SELECT id, train_dir FROM individuals").fetchall())
    con.close()
    for i, r in warm_children(a, task, method, seed):
        cold_dir = os.path.join(a.out, "cold", f"{task}-{method}-{seed}-{i}")
        try:
            rows = curve_rows(os.path.join(cold_dir, "curve.csv"))
        except OSError:
            continue
        if not rows:
            continue
        target = float(rows[-1][5])
        reached = first_step_reaching(os.path.join(dirs[i], "curve.csv"), target)
        out.append(None if reached is None else reached / a.steps)
        with open(os.path.join(cold_dir, "result.json")) as f:
            pairs.append((r["fitness"], json.load(f)["fitness"]))
    return out, pairs


def measure(a):
    rng = random.Random(20)
    study = {"settings": {k: getattr(a, k) for k in ("tasks", "seeds", "methods", "steps", "generations",
                                                    "individuals", "final_top_k", "final_seeds", "train_set", "set")},
             "warm_steps": warm_steps(a), "rows": []}
    for task in a.tasks:
        for method in a.methods:
            row = {"task": task, "method": method, "per_seed": {}}
            if method == "expert":
                for seed in a.seeds:
                    fits = []
                    for r in range(a.final_seeds):
                        with open(os.path.join(a.out, "expert", f"{task}-{seed}-{r}", "result.json")) as f:
                            fits.append(json.load(f)["fitness"])
                    row["per_seed"][seed] = {"final_best": statistics.fmean(fits)}
            else:
                for seed in a.seeds:
                    row["per_seed"][seed] = read_run(os.path.join(a.out, "runs", f"{task}-{method}-{seed}"))
            finals = [v["final_best"] for v in row["per_seed"].values() if v.get("final_best") is not None]
            row["final"] = bootstrap(finals, rng) if finals else None
            if method != "expert":
                runs = list(row["per_seed"].values())
                row["in_run_best"] = statistics.fmean(v["in_run_best"] for v in runs)
                row["steps"] = statistics.fmean(v["steps"] for v in runs)
                cpu = sum(v["cpu_seconds"] for v in runs)
                row["evaluations_per_cpu_hour"] = sum(v["trainings"] for v in runs) / (cpu / 3600) if cpu > 0 else None
            if method in WARM:
                ratios, pairs = warm_ratios(a, task, method)
                row["warm_vs_cold_fitness"] = pairs
                row["warm_at_least_cold"] = sum(w >= c for w, c in pairs)
                row["median_warm_minus_cold"] = statistics.median(w - c for w, c in pairs) if pairs else None
                reached = sorted(r for r in ratios if r is not None)
                row["warm_children_measured"] = len(ratios)
                row["warm_reached"] = len(reached)
                # a child that never reached it counts as needing more than its whole budget
                padded = sorted(reached + [math.inf] * (len(ratios) - len(reached)))
                row["median_steps_to_cold_fitness"] = statistics.median(padded) if padded else None
            study["rows"].append(row)
    return study


# --- reporting ---------------------------------------------------------------

def fmt(x, digits=3):
    if x is None:
        return ""
    if isinstance(x, float) and math.isinf(x):
        return "not reached"
    return f"{x:.{digits}f}"


def table(study):
    s = study["settings"]
    lines = [f"Tasks {', '.join(s['tasks'])}; run seeds {', '.join(map(str, s['seeds']))}; cold trainings of "
             f"{s['steps']} steps, {s['generations']} generations of {s['individuals']}; warm children "
             f"{study['warm_steps']} steps; each run's top {s['final_top_k']} re-evaluated on {s['final_seeds']} "
             f"fresh seeds; the expert trained alone on {s['final_seeds']} seeds per run seed.", "",
             "| task | method | final best (re-evaluated), mean | 90% interval over run seeds | in-run best | "
             "env steps per run | evaluations per CPU-hour | warm: median steps to cold fitness | "
             "warm child's fitness against its program's cold fitness |",
             "|---|---|---:|---|---:|---:|---:|---:|---|"]
    for r in study["rows"]:
        f = r.get("final")
        interval = f"{fmt(f[1])} to {fmt(f[2])}" if f else ""
        warm = ""
        if "median_steps_to_cold_fitness" in r and r["median_steps_to_cold_fitness"] is not None:
            warm = (f"{fmt(r['median_steps_to_cold_fitness'], 2)} of cold ({r['warm_reached']} of "
                    f"{r['warm_children_measured']} reached)")
        versus = ""
        if r.get("warm_vs_cold_fitness"):
            versus = (f"median difference {r['median_warm_minus_cold']:+.3f}; at least as fit in "
                      f"{r['warm_at_least_cold']} of {len(r['warm_vs_cold_fitness'])}")
        lines.append(f"| {r['task']} | {r['method']} | {fmt(f[0]) if f else ''} | {interval} | "
                     f"{fmt(r.get('in_run_best'))} | {fmt(r.get('steps'), 0)} | "
                     f"{fmt(r.get('evaluations_per_cpu_hour'), 0)} | {warm} | {versus} |")
    return "\n".join(lines) + "\n"


COLOURS = {"revolve": "#c0392b", "eureka": "#2e86c1", "mutation-only": "#27ae60", "crossover-only": "#8e44ad",
           "revolve+replay": "#e67e22", "revolve+replay+weights": "#7f6000", "expert": "#555555"}


def mean_curve(row):
    curves = [v["curve"] for v in row["per_seed"].values()]
    n = min(len(c) for c in curves)
    return [(statistics.fmean(c[i][0] for c in curves), statistics.fmean(c[i][1] for c in curves)) for i in range(n)]


def svg(study):
    tasks = study["settings"]["tasks"]
    w, panel, pad = 720, 320, 60
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{panel * len(tasks)}" '
             'font-family="sans-serif" font-size="12">']
    for k, task in enumerate(tasks):
        top = k * panel
        rows = [r for r in study["rows"] if r["task"] == task]
        curves = {r["method"]: mean_curve(r) for r in rows if r["method"] != "expert"}
        expert = next((r["final"][0] for r in rows if r["method"] == "expert" and r.get("final")), None)
        ys = [y for c in curves.values() for _, y in c] + ([expert] if expert is not None else [])
        xmax = max(x for c in curves.values() for x, _ in c)
        lo, hi = min(ys), max(ys)
        if hi - lo < 1e-9:
            lo, hi = lo - 0.5, hi + 0.5
        X = lambda x: pad + (w - 2 * pad - 150) * x / xmax
        Y = lambda y: top + panel - 50 - (panel - 100) * (y - lo) / (hi - lo)
        parts.append(f'<text x="{pad}" y="{top + 24}" font-size="14">{task}: best fitness so far (mean over run seeds) '
                     f'against cumulative environment steps</text>')
        parts.append(f'<line x1="{pad}" y1="{top + panel - 50}" x2="{X(xmax)}" y2="{top + panel - 50}" stroke="#999"/>')
        parts.append(f'<text x="{pad - 50}" y="{Y(hi) + 4:.1f}">{hi:.3g}</text>'
                     f'<text x="{pad - 50}" y="{Y(lo) + 4:.1f}">{lo:.3g}</text>')
        parts.append(f'<text x="{X(xmax) - 60:.1f}" y="{top + panel - 32}">{xmax:,.0f} steps</text>'
                     f'<text x="{pad - 3}" y="{top + panel - 32}">0</text>')
        for j, (method, c) in enumerate(curves.items()):
            pts = " ".join(f"{X(x):.1f},{Y(y):.1f}" for x, y in c)
            parts.append(f'<polyline points="{pts}" fill="none" stroke="{COLOURS[method]}" stroke-width="2"/>')
            parts.append(f'<text x="{w - 200}" y="{top + 50 + 16 * j}" fill="{COLOURS[method]}">{method}</text>')
        if expert is not None:
            parts.append(f'<line x1="{pad}" y1="{Y(expert):.1f}" x2="{X(xmax):.1f}" y2="{Y(expert):.1f}" '
                         f'stroke="{COLOURS["expert"]}" stroke-dasharray="4 3"/>')
            parts.append(f'<text x="{w - 200}" y="{top + 50 + 16 * len(curves)}" fill="{COLOURS["expert"]}">'
                         'expert alone (re-evaluated)</text>')
    parts.append("</svg>")
    return "\n".join(parts) + "\n"


def main(argv):
    a = parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    if not a.report_only:
        run_all(a)
    study = measure(a)
    with open(os.path.join(a.out, "study.json"), "w") as f:
        json.dump(study, f, indent=1, default=lambda x: None)
    with open(os.path.join(a.out, "table.md"), "w") as f:
        f.write(table(study))
    with open(os.path.join(a.out, "best_fitness.svg"), "w") as f:
        f.write(svg(study))
    sys.stdout.write(table(study))
    print(f"study: {os.path.join(a.out, 'table.md')}, {os.path.join(a.out, 'best_fitness.svg')}")


if __name__ == "__main__":
    main(sys.argv[1:])
