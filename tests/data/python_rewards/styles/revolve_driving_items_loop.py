# REvolve style: components filled into a dictionary and summed with a loop
# over its items (unrolled), weights in a second dictionary.
# task: driving
# expect: ok
import numpy as np


def compute_reward(speed, collision, min_pos, action_list):
    weights = {"speed": 1.0, "position": 0.5, "smooth": 0.25}
    reward_components = {}
    reward_components["speed"] = np.exp(-((speed - 9.75) ** 2) / 2.0)
    reward_components["position"] = np.exp(-min_pos / 0.5)
    reward_components["smooth"] = -np.std(action_list)
    total_reward = 0.0
    for key, value in reward_components.items():
        total_reward += weights[key] * value
    if collision:
        total_reward -= 10.0
    return total_reward, reward_components
