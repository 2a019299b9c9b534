#!/usr/bin/python3
"""The cart task's own trainer: a trainer that is not revolvec.

revolvec runs it once per individual under the external-trainer contract
(docs/tasks.md): it gets the reward program, the task folder, the seed, the
step budget and an output folder, and leaves result.json there. The cart is
simulated here with numpy; the policy is linear in (goal - position,
velocity, 1) through tanh, trained by basic random search on the returns of
the reward program, which `revolvec eval` computes for a whole batch of
steps at a time.
"""
import argparse
import json
import os
import subprocess
import sys
import time
import tomllib

import numpy as np

DT = 0.05          # seconds per step (task.toml's episode.control_seconds)
PUSH = 2.0         # m/s^2 at action 1
FRICTION = 0.5     # 1/s
RAIL = 2.0         # the rail's ends, m
DIRECTIONS = 4     # random-search directions per iteration (each tried + and -)
NOISE = 0.5        # their scale
STEP_SIZE = 0.3    # the update's scale
EVAL_EPISODES = 5


def simulate(theta, rng, steps):
    """One episode: the variables of every step and the final (position, goal)."""
    x, goal, v = rng.uniform(-1.5, 1.5), rng.uniform(-1.0, 1.0), 0.0
    rows = []
    for _ in range(steps):
        a = float(np.clip(np.tanh(theta @ np.array([goal - x, v, 1.0])), -1.0, 1.0))
        v += (PUSH * a - FRICTION * v) * DT
        x += v * DT
        if abs(x) > RAIL:
            x, v = float(np.clip(x, -RAIL, RAIL)), 0.0
        rows.append({"position": x, "velocity": v, "goal": goal, "action": [a]})
    return rows, x, goal


def evaluate_program(revolvec, program, task, rows):
    """The program's total and components at every step, by `revolvec eval`."""
    text = "".join(json.dumps(r) + "\n" for r in rows)
    done = subprocess.run([revolvec, "eval", program, "--task", task, "-i", "-", "--format", "json"],
                          input=text, capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError("revolvec eval failed: " + (done.stderr or done.stdout).strip())
    return [json.loads(line) for line in done.stdout.splitlines() if line.strip()]


class Stats:
    """Per-component statistics in revolvec's component_stats layout."""

    def __init__(self):
        self.outputs, self.episodes, self.steps = {}, 0, 0

    def add_checkpoint(self, episodes):
        names = sorted({n for ep in episodes for step in ep for n in step["components"]}) + ["total"]
        for name in names:
            per_episode = [[s["total"] if name == "total" else s["components"][name] for s in ep] for ep in episodes]
            flat = [v for ep in per_episode for v in ep]
            sums = [sum(ep) for ep in per_episode]
            out = self.outputs.setdefault(name, {"checkpoints": [], "episode_sums": [], "run": []})
            out["episode_sums"] += sums
            out["run"] += flat
            out["checkpoints"].append({
                "episodes": self.episodes + len(episodes), "steps": self.steps + len(flat),
                "mean_episode_sum": float(np.mean(sums)),
                "step": {"count": len(flat), "min": min(flat), "mean": float(np.mean(flat)), "max": max(flat)}})
        self.episodes += len(episodes)
        self.steps += sum(len(ep) for ep in episodes)

    def to_json(self):
        outputs = {}
        for name, o in self.outputs.items():
            run = o["run"]
            outputs[name] = {"checkpoints": o["checkpoints"], "episode_sums": o["episode_sums"],
                             "run": {"count": len(run), "min": min(run), "mean": float(np.mean(run)), "max": max(run)}}
        return {"episodes": self.episodes, "steps": self.steps, "outputs": outputs}


def train(args, task_name, max_steps):
    rng = np.random.default_rng(args.seed)
    theta = np.zeros(3)
    stats = Stats()
    iterations = max(1, args.steps // (2 * DIRECTIONS * max_steps))
    for _ in range(iterations):
        deltas = rng.standard_normal((DIRECTIONS, 3))
        seeds = rng.integers(0, 2**63, DIRECTIONS)
        episodes = []
        for delta, seed in zip(deltas, seeds):
            for sign in (1.0, -1.0):
                rows, _, _ = simulate(theta + sign * NOISE * delta, np.random.default_rng(seed), max_steps)
                episodes.append(rows)
        flat = [row for ep in episodes for row in ep]
        values = evaluate_program(args.revolvec, args.program, args.task, flat)
        per_episode = [values[k * max_steps:(k + 1) * max_steps] for k in range(len(episodes))]
        returns = np.array([sum(v["total"] for v in ep) for ep in per_episode])
        stats.add_checkpoint(per_episode)
        gain = returns[0::2] - returns[1::2]
        spread = returns.std() or 1.0
        theta = theta + STEP_SIZE / (DIRECTIONS * spread) * (gain @ deltas)
    return theta, stats, iterations


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    for name in ("revolvec", "program", "task", "out"):
        p.add_argument("--" + name, required=True)
    p.add_argument("--seed", type=int, required=True)
    p.add_argument("--steps", type=int, required=True)
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.task, "task.toml"), "rb") as f:
        task = tomllib.load(f)
    name, max_steps = task["task"]["name"], task["episode"]["max_steps"]
    started = time.monotonic()
    result = {"version": 1, "task": name, "steps": args.steps, "seed": args.seed}
    try:
        theta, stats, iterations = train(args, name, max_steps)
        rng = np.random.default_rng(args.seed + 1)
        finals = [simulate(theta, rng, max_steps)[1:] for _ in range(EVAL_EPISODES)]
        fitness = [float(np.clip(1.0 - abs(x - g), 0.0, 1.0)) for x, g in finals]
        wall = time.monotonic() - started
        result.update({"status": "ok", "fitness": float(np.mean(fitness)),
                       "evaluation": {"episodes": EVAL_EPISODES, "fitness": fitness},
                       "component_stats": stats.to_json(), "policy_parameters": theta.tolist(),
                       "steps_used": iterations * 2 * DIRECTIONS * max_steps,
                       "wall_seconds": wall, "steps_per_second": args.steps / wall if wall > 0 else 0.0})
        code = 0
    except Exception as e:  # the contract: a failed training says why in result.json
        result.update({"status": "failed", "error": str(e)})
        code = 1
    with open(os.path.join(args.out, "result.json.tmp"), "w") as f:
        json.dump(result, f, indent=2)
    os.replace(os.path.join(args.out, "result.json.tmp"), os.path.join(args.out, "result.json"))
    print(f"cart trainer: {result['status']}, fitness {result.get('fitness', 'none')}")
    return code


if __name__ == "__main__":
    sys.exit(main())
