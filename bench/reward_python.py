"""The paper's method, per step: the printed Python reward (boxes 13, 15, 17)
called once per environment step, and numpy-vectorised versions over N
environments at once. Prints JSON for bench_reward's --python option:
{reward: {per_call_ns, batched_64_ns, batched_1024_ns}} (medians).

Run with Debian's Python and numpy: /usr/bin/python3 bench/reward_python.py
"""
import json
import os
import sys
import timeit

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'tests', 'python'))
import paper_rewards as pr  # noqa: E402  (the printed functions, line wraps repaired)

rng = np.random.default_rng(1)


def median_ns(fn, number):
    times = timeit.repeat(fn, number=number, repeat=7)
    return sorted(times)[3] / number * 1e9


def driving_batch(speed, collision, min_pos, action_list):
    """Box 13 over N environments (arrays), the same arithmetic as the scalar code."""
    collision_penalty = np.where(collision, -100.0, 0.0)
    inactivity_penalty = np.where(speed < 4.5, -10.0, 0.0)
    in_range = (9.0 <= speed) & (speed <= 10.5)
    speed_score = np.where(in_range, 1 - np.abs(speed - 9.75) / 1.75, -1.0)
    speed_reward = 2.0 * (1 / (1 + np.exp(-speed_score / 0.5)))
    position_reward = 1.0 * np.exp(-min_pos / 0.1)
    smoothness_reward = 0.5 * np.exp(-np.std(action_list, axis=1) / 0.1)
    summed = collision_penalty + inactivity_penalty + speed_reward + position_reward + smoothness_reward
    total = np.where(collision_penalty < 0, collision_penalty,
                     np.where(inactivity_penalty < 0, inactivity_penalty, summed))
    return np.clip(total, -1, 1), (collision_penalty, inactivity_penalty, speed_reward,
                                   position_reward, smoothness_reward)


def humanoid_batch(obs):
    speed_reward = np.exp(obs[:, 22] * 0.1) - 1
    orientation_penalty = -np.var(obs[:, 1:5], axis=1) * 0.05
    z = obs[:, 0]
    health_penalty = np.where((1.0 < z) & (z < 2.0), 0.0, -np.exp(-np.abs(z - 1.5) * 1.0))
    return speed_reward + orientation_penalty + health_penalty, (speed_reward, orientation_penalty,
                                                                  health_penalty)


def door_batch(obs):
    palm_to_handle = np.linalg.norm(obs[:, 35:38], axis=1)
    hinge = obs[:, 28]
    dist_cost = -np.exp(-palm_to_handle / 10.0)
    hinge_reward = np.where(hinge < 1.35, np.exp((hinge - 1.35) / 5.0), 1.0)
    bonus = np.where(hinge >= 1.35, 100.0, 0.0)
    return dist_cost + hinge_reward + bonus, (dist_cost, hinge_reward, bonus)


def bench_driving():
    speed, min_pos = float(rng.uniform(0, 15)), float(rng.uniform(0, 3))
    actions = list(rng.uniform(-0.8, 0.8, 4))
    out = {'per_call_ns': median_ns(lambda: pr.box13(0.0, 0.0, speed, False, min_pos, actions), 20000)}
    for n in (64, 1024):
        s, m, a = rng.uniform(0, 15, n), rng.uniform(0, 3, n), rng.uniform(-0.8, 0.8, (n, 4))
        c = rng.uniform(0, 1, n) < 0.1
        out[f'batched_{n}_ns'] = median_ns(lambda: driving_batch(s, c, m, a), 2000) / n
    return out


def bench_obs(scalar, batch, width, hinge_index=None):
    obs = rng.uniform(-1, 1, width)
    obs[0] = 1.5
    out = {'per_call_ns': median_ns(lambda: scalar(obs), 20000)}
    for n in (64, 1024):
        many = rng.uniform(-1, 1, (n, width))
        out[f'batched_{n}_ns'] = median_ns(lambda: batch(many), 2000) / n
    return out


def main():
    result = {
        'box13_revolve_driving': bench_driving(),
        'box15_revolve_humanoid': bench_obs(pr.box15, humanoid_batch, 376),
        'box17_revolve_door': bench_obs(lambda o: pr.box17(o, None, None), door_batch, 39),
    }
    json.dump(result, sys.stdout)
    print()


if __name__ == '__main__':
    main()
