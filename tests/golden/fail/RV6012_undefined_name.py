# `revolvec import`: a name defined on one branch only.
# task: driving
# expect: RV6012 at 8
import numpy as np
def compute_reward(speed, collision):
    if not collision:
        speed_reward = np.exp(-abs(speed - 9.75))
    return speed_reward, {"speed_reward": speed_reward}
