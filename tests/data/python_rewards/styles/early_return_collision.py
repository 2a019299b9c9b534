# Early returns: a collision ends the computation with its own values (the
# same components); the rest is the other branch.
# task: driving
# expect: ok
import numpy as np


def compute_reward(speed, collision, min_pos, distance):
    if collision:
        return -10.0, {"speed": 0.0, "position": 0.0, "safety": -10.0}
    speed_reward = np.exp(-((speed - 9.75) / 1.75) ** 2)
    position_reward = np.exp(-2.0 * min_pos)
    safety = -(6.0 - distance) / 6.0 if distance < 6.0 else 0.0
    if speed < 1.0:
        return safety - 1.0, {"speed": speed_reward, "position": position_reward, "safety": safety}
    return speed_reward + position_reward + safety, {"speed": speed_reward, "position": position_reward,
                                                     "safety": safety}
