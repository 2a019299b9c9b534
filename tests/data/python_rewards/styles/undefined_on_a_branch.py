# Untranslatable: a name the `if` defines on one branch only, read after it
# (Python raises NameError on the other path).
# task: driving
# expect: RV6012 at 12
import numpy as np


def compute_reward(speed, collision):
    if not collision:
        speed_reward = np.exp(-abs(speed - 9.75))
    penalty = -10.0 if collision else 0.0
    return speed_reward + penalty, {"speed_reward": speed_reward, "penalty": penalty}
