# REvolve style, untranslatable: a mutable default argument used as memory.
# task: driving
# expect: RV6005 at 7
import numpy as np


def compute_reward(speed, action_list, history=[]):
    history.append(speed)
    trend = speed - np.mean(history)
    smooth = -np.std(action_list)
    return trend + smooth, {"trend": trend, "smooth": smooth}
