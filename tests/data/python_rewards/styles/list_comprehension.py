# Untranslatable: a list comprehension (the reward language needs
# `sum(action_list ** 2)`).
# task: driving
# expect: RV6009 at 9
import numpy as np


def compute_reward(speed, action_list):
    steering_energy = sum([a ** 2 for a in action_list])
    speed_reward = np.exp(-abs(speed - 9.75))
    return speed_reward - steering_energy, {"speed_reward": speed_reward, "steering": -steering_energy}
