# Many constructs at once: module constants and a constant dict, a helper
# with an early return, a temperature parameter with a default, norms of
# order 1 and inf, one-sided clips, the sample variance (ddof=1), int(),
# round(), // and % of floats, strided slices, where, all, a conditional
# accumulation.
# task: driving
# expect: ok
import math
import numpy as np

K = 3
W = {"a": 1.0}
def helper(x, t):
    if x > 0:
        return np.exp(-x / t)
    return 0.0
def compute_reward(action_list, speed, min_pos, collision, temp=0.5):
    a = np.linalg.norm(action_list, ord=1) + np.linalg.norm(action_list, np.inf)
    b = np.clip(speed, None, 3.0) + np.clip(speed, 0, None) + math.pi * np.maximum(speed, min_pos)
    c = np.argmax(action_list) + len(action_list) + action_list[K] + action_list[-K:].sum()
    d = np.dot(action_list, action_list) + np.prod(action_list) + np.var(action_list, ddof=1)
    e = helper(min_pos, temp) + W["a"] + (1 if collision else 0) + float(collision) + int(speed) + round(speed)
    f = np.all(action_list < 1) or not collision
    g = -speed ** 2 + (-speed) ** 2 + 2 ** -speed + speed // 2 + speed % 3
    h = np.sum(np.where(action_list > 0, action_list, 0.0)) + np.mean(action_list[::2]) + np.hypot(speed, min_pos)
    total = a + b + c + d + e + g + h
    if f:
        total *= 2
    return total, {"a": a, "b": b, "c": c, "d": d, "e": e, "g": g, "h": h}
