# `revolvec import`: a numpy function without a counterpart.
# task: driving
# expect: RV6007 at 6
import numpy as np
def compute_reward(action_list):
    smooth = -np.percentile(np.abs(action_list), 90)
    return smooth, {"smooth": smooth}
