# REvolve style, untranslatable: a counter kept as an attribute of the
# function itself.
# task: driving
# expect: RV6005 at 9
import numpy as np


def compute_reward(speed, collision):
    compute_reward.calls = getattr(compute_reward, "calls", 0) + 1
    speed_reward = np.exp(-abs(speed - 9.75))
    crash = -100.0 if collision else 0.0
    return speed_reward + crash, {"speed_reward": speed_reward, "crash": crash}
