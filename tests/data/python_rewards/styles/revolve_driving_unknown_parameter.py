# REvolve style, untranslatable as written: a parameter the driving schema
# does not declare (it calls min_pos `min_position`).
# task: driving
# expect: RV6003 at 8
import numpy as np


def compute_reward(speed, min_position):
    speed_reward = np.exp(-abs(speed - 9.75))
    position_reward = np.exp(-min_position / 0.1)
    return speed_reward + position_reward, {"speed_reward": speed_reward, "position_reward": position_reward}
