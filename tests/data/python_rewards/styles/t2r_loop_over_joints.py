# Text2Reward style, untranslatable: a Python loop over the elements of a
# vector (the reward language needs `sum(joint_velocities ** 2)`).
# task: humanoid
# expect: RV6004 at 10
import numpy as np


def compute_reward(x_velocity, joint_velocities):
    cost = 0.0
    for v in joint_velocities:
        cost += v ** 2
    return x_velocity - 0.001 * cost, {"forward": x_velocity, "cost": -0.001 * cost}
