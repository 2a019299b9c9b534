#!/usr/bin/env python3
"""Reads the runs of bench/compare_strategies.sh and writes OUT/table.md and
OUT/best_fitness.svg: per environment and strategy, the best fitness found
so far after each generation (mean over seeds), the final best, and the
expert reward's fitness. Standard library only (sqlite3, json)."""
import json
import os
import sqlite3
import sys


def best_so_far(db_path):
    con = sqlite3.connect(f"file:{db_path}?mode=ro", uri=True)
    rows = con.execute(
        "SELECT generation, MAX(raw_fitness) FROM individuals WHERE raw_fitness IS NOT NULL "
        "GROUP BY generation ORDER BY generation").fetchall()
    con.close()
    out, best = [], float("-inf")
    for _, f in rows:
        best = max(best, f)
        out.append(best)
    return out


def expert_fitness(path):
    try:
        with open(os.path.join(path, "result.json")) as f:
            r = json.load(f)
        return r["fitness"] if r.get("status") == "ok" else None
    except (OSError, ValueError, KeyError):
        return None


def mean(xs):
    xs = [x for x in xs if x is not None]
    return sum(xs) / len(xs) if xs else None


def svg(curves, expert, path):
    w, h, pad = 640, 300 * len(curves), 50
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="12">']
    colours = {"revolve": "#c0392b", "eureka": "#2e86c1", "expert": "#555"}
    for k, (env, by_strategy) in enumerate(curves.items()):
        top = k * 300
        values = [v for c in by_strategy.values() for v in c] + [x for x in [expert.get(env)] if x is not None]
        lo, hi = min(values), max(values)
        if hi - lo < 1e-9:
            lo, hi = lo - 0.5, hi + 0.5
        n = max(len(c) for c in by_strategy.values())
        x = lambda i: pad + (w - 2 * pad) * (i / max(1, n - 1))
        y = lambda v: top + 250 - 200 * (v - lo) / (hi - lo)
        parts.append(f'<text x="{pad}" y="{top + 30}" font-size="14">{env}: best fitness so far per generation</text>')
        parts.append(f'<line x1="{pad}" y1="{top+250}" x2="{w-pad}" y2="{top+250}" stroke="#999"/>')
        parts.append(f'<text x="5" y="{y(hi)+4:.1f}">{hi:.3g}</text><text x="5" y="{y(lo)+4:.1f}">{lo:.3g}</text>')
        for i in range(n):
            parts.append(f'<text x="{x(i)-3:.1f}" y="{top+268}">{i}</text>')
        for j, (strategy, c) in enumerate(by_strategy.items()):
            pts = " ".join(f"{x(i):.1f},{y(v):.1f}" for i, v in enumerate(c))
            parts.append(f'<polyline points="{pts}" fill="none" stroke="{colours[strategy]}" stroke-width="2"/>')
            parts.append(f'<text x="{w-pad-80}" y="{top+50+16*j}" fill="{colours[strategy]}">{strategy}</text>')
        if expert.get(env) is not None:
            yy = y(expert[env])
            parts.append(f'<line x1="{pad}" y1="{yy:.1f}" x2="{w-pad}" y2="{yy:.1f}" stroke="#555" stroke-dasharray="4"/>')
            parts.append(f'<text x="{w-pad-80}" y="{top+82}" fill="#555">expert</text>')
    parts.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(parts))


def main():
    out, envs, seeds = sys.argv[1], sys.argv[2].split(), sys.argv[3].split()
    lines, curves, expert, per_seed, expert_seeds = [], {}, {}, {}, {}
    for env in envs:
        curves[env] = {}
        expert_seeds[env] = [expert_fitness(os.path.join(out, "expert", f"{env}-{s}")) for s in seeds]
        expert[env] = mean(expert_seeds[env])
        for strategy in ["revolve", "eureka"]:
            runs = [best_so_far(os.path.join(out, "runs", f"{env}-{strategy}-{s}", "run.db")) for s in seeds]
            runs = [r for r in runs if r]
            n = min(len(r) for r in runs)
            curves[env][strategy] = [sum(r[g] for r in runs) / len(runs) for g in range(n)]
            per_seed[(env, strategy)] = [r[n - 1] for r in runs]
    n = max(len(c) for e in curves.values() for c in e.values())
    show = lambda xs: ", ".join("-" if x is None else f"{x:.3f}" for x in xs)
    lines.append("| environment | method | " + " | ".join(f"gen {g}" for g in range(n)) + " | final best | per seed |")
    lines.append("|---|---|" + "---:|" * (n + 1) + "---|")
    for env in envs:
        for strategy, c in curves[env].items():
            lines.append(f"| {env} | {strategy} | " + " | ".join(f"{v:.3f}" for v in c) +
                         f" | {c[-1]:.3f} | {show(per_seed[(env, strategy)])} |")
        e = expert[env]
        lines.append(f"| {env} | expert reward | " + " | ".join("" for _ in range(n)) +
                     f" | {e:.3f} | {show(expert_seeds[env])} |" if e is not None
                     else f"| {env} | expert reward | (no result) |")
    table = "\n".join(lines) + f"\n\n(mean over seeds {', '.join(seeds)})\n"
    with open(os.path.join(out, "table.md"), "w") as f:
        f.write(table)
    svg(curves, expert, os.path.join(out, "best_fitness.svg"))
    print(table)
    print(f"wrote {out}/table.md and {out}/best_fitness.svg")


if __name__ == "__main__":
    main()
