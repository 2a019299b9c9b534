"""The Python package's cost, side by side with numpy and torch, in one run.

For the paper's boxes 13, 15 and 17 (examples/paper/*.rv, and the same
rewards written in numpy in bench/reward_python.py and in torch below):
  - one call from Python: reward(dict of the variables it reads),
    reward(flat float64 array of the slots), and the paper's own Python
    function (tests/python/paper_rewards.py) for comparison;
  - reward.batch per environment at N = 1, 64, 1024, 65536, from one
    (N, slots) float64 array in Fortran order (read in place) and from a
    C-order one (transposed by numpy first), against the numpy and the torch
    versions over the same N (torch on the CPU, float64, one thread, as the
    JIT's batch runs on one thread).
Medians of 7 repeats, ns; totals are checked to agree with numpy first.

Run: PYTHONPATH=build/python /usr/bin/python3 bench/python_package.py [--quick]
"""
import os
import sys
import timeit

import numpy as np
import torch

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "tests", "python"))
import paper_rewards as pr  # noqa: E402
import reward_python as rp  # noqa: E402
import revolvec  # noqa: E402

torch.set_num_threads(1)
rng = np.random.default_rng(3)
SIZES = (1, 64, 1024, 65536)


def median_ns(fn, budget_s=0.02):
    number = 1
    while True:  # calls per repeat: enough for about budget_s
        t = timeit.timeit(fn, number=number)
        if t > budget_s or number >= 1 << 20:
            break
        number *= 4
    times = timeit.repeat(fn, number=number, repeat=7)
    return sorted(times)[3] / number * 1e9


def driving_torch(speed, collision, min_pos, action_list):
    collision_penalty = torch.where(collision, -100.0, 0.0).double()
    inactivity_penalty = torch.where(speed < 4.5, -10.0, 0.0).double()
    in_range = (9.0 <= speed) & (speed <= 10.5)
    speed_score = torch.where(in_range, 1 - torch.abs(speed - 9.75) / 1.75, torch.tensor(-1.0, dtype=torch.float64))
    speed_reward = 2.0 * torch.sigmoid(speed_score / 0.5)
    position_reward = torch.exp(-min_pos / 0.1)
    smoothness_reward = 0.5 * torch.exp(-torch.std(action_list, dim=1, unbiased=False) / 0.1)
    summed = collision_penalty + inactivity_penalty + speed_reward + position_reward + smoothness_reward
    total = torch.where(collision_penalty < 0, collision_penalty,
                        torch.where(inactivity_penalty < 0, inactivity_penalty, summed))
    return torch.clamp(total, -1, 1)


def humanoid_torch(obs):
    speed_reward = torch.exp(obs[:, 22] * 0.1) - 1
    orientation_penalty = -torch.var(obs[:, 1:5], dim=1, unbiased=False) * 0.05
    z = obs[:, 0]
    health_penalty = torch.where((1.0 < z) & (z < 2.0), torch.zeros_like(z), -torch.exp(-torch.abs(z - 1.5)))
    return speed_reward + orientation_penalty + health_penalty


def door_torch(obs):
    palm_to_handle = torch.linalg.norm(obs[:, 35:38], dim=1)
    hinge = obs[:, 28]
    dist_cost = -torch.exp(-palm_to_handle / 10.0)
    hinge_reward = torch.where(hinge < 1.35, torch.exp((hinge - 1.35) / 5.0), torch.ones_like(hinge))
    bonus = torch.where(hinge >= 1.35, 100.0, 0.0).double()
    return dist_cost + hinge_reward + bonus


def driving_case(program):
    slot = {v["name"]: v["slot"] for v in revolvec.task("driving").variables}

    def slots(n):
        x = np.zeros((n, program.slot_count))
        x[:, slot["speed"]] = rng.uniform(0, 15, n)
        x[:, slot["collision"]] = rng.uniform(0, 1, n) < 0.1
        x[:, slot["min_pos"]] = rng.uniform(0, 3, n)
        x[:, slot["action_list"]:slot["action_list"] + 4] = rng.uniform(-0.8, 0.8, (n, 4))
        return x

    def columns(x):
        a = slot["action_list"]
        return x[:, slot["speed"]], x[:, slot["collision"]] > 0.5, x[:, slot["min_pos"]], x[:, a:a + 4]

    def single(x):
        s, c, m, a = columns(x[None, :])
        return {"speed": s[0], "collision": bool(c[0]), "min_pos": m[0], "action_list": a[0]}

    return dict(slots=slots, numpy=lambda x: rp.driving_batch(*columns(x))[0],
                torch=lambda t: driving_torch(*columns(t)), single=single,
                paper=lambda d: pr.box13(0.0, 0.0, d["speed"], d["collision"], d["min_pos"], list(d["action_list"])))


def observation_case(program, numpy_fn, torch_fn, paper_fn, width):
    def slots(n):
        x = np.zeros((n, program.slot_count))
        x[:, :width] = rng.uniform(-1, 1, (n, width))
        x[:, 0] = rng.uniform(0.5, 2.5, n)
        return x

    return dict(slots=slots, numpy=lambda x: numpy_fn(x[:, :width])[0], torch=lambda t: torch_fn(t[:, :width]),
                single=lambda x: {"observation": x[:width]}, paper=lambda d: paper_fn(d["observation"]))


def measure(name, program, case):
    reward = program.compile()
    check = case["slots"](1024)
    np.testing.assert_allclose(reward.batch(check)[0], case["numpy"](check), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(case["torch"](torch.from_numpy(check)).numpy(), case["numpy"](check), rtol=1e-12)
    one = case["slots"](1)[0]
    values = case["single"](one)
    row = {"reward": name,
           "dict": median_ns(lambda: reward(values)),
           "flat": median_ns(lambda: reward(one)),
           "paper": median_ns(lambda: case["paper"](values))}
    for n in SIZES:
        x = case["slots"](n)
        fortran, tensor = np.asfortranarray(x), torch.from_numpy(x)
        row[f"F{n}"] = median_ns(lambda: reward.batch(fortran)) / n
        row[f"C{n}"] = median_ns(lambda: reward.batch(x)) / n
        row[f"np{n}"] = median_ns(lambda: case["numpy"](x)) / n
        row[f"torch{n}"] = median_ns(lambda: case["torch"](tensor)) / n
    return row


def main():
    if "--quick" in sys.argv:
        global SIZES
        SIZES = (1, 1024)
    paper = os.path.join(HERE, "..", "examples", "paper")
    box13 = revolvec.check(os.path.join(paper, "box13_revolve_driving.rv"))
    box15 = revolvec.check(os.path.join(paper, "box15_revolve_humanoid.rv"))
    box17 = revolvec.check(os.path.join(paper, "box17_revolve_door.rv"))
    rows = [measure("box 13 (driving)", box13, driving_case(box13)),
            measure("box 15 (humanoid)", box15, observation_case(box15, rp.humanoid_batch, humanoid_torch,
                                                                 pr.box15, 376)),
            measure("box 17 (door)", box17, observation_case(box17, rp.door_batch, door_torch, lambda o: pr.box17(o, None, None), 39))]
    print("One call from Python, ns (median of 7):\n")
    print("| reward | reward(dict) | reward(flat array) | the paper's Python function |")
    print("|---|---|---|---|")
    for r in rows:
        print(f"| {r['reward']} | {r['dict']:.0f} | {r['flat']:.0f} | {r['paper']:.0f} |")
    print("\nreward.batch per environment, ns (median of 7); numpy / F is the speed-up over numpy:\n")
    print("| reward | N | batch, F order | batch, C order | numpy | torch | numpy / F | torch / F |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        for n in SIZES:
            f, c, npy, tch = r[f"F{n}"], r[f"C{n}"], r[f"np{n}"], r[f"torch{n}"]
            print(f"| {r['reward']} | {n} | {f:.1f} | {c:.1f} | {npy:.1f} | {tch:.1f} | {npy / f:.1f}x | {tch / f:.1f}x |")


if __name__ == "__main__":
    main()
