# `revolvec import`: a lambda inside the reward.
# task: driving
# expect: RV6009 at 6
import numpy as np
def compute_reward(speed, min_pos):
    shape = lambda x, t: np.exp(-x / t)
    return shape(min_pos, 0.1), {"position": shape(min_pos, 0.1)}
