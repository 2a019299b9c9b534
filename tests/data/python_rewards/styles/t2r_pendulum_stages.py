# Text2Reward style: a staged reward with early returns (each returning the
# same components), elif chains and math functions.
# task: pendulum
# expect: ok
import math

import numpy as np


def compute_reward(pole_angle, pole_angular_velocity, cart_position):
    angle = abs(math.atan2(math.sin(pole_angle), math.cos(pole_angle)))
    if abs(cart_position) > 2.4:
        return -10.0, {"stage": -10.0, "shaping": 0.0}
    if angle < 0.2:
        stage = 2.0
        shaping = 1.0 - angle / 0.2 - 0.01 * pole_angular_velocity ** 2
    elif angle < 1.0:
        stage = 1.0
        shaping = math.exp(-angle)
    else:
        stage = 0.0
        shaping = 0.1 * math.cos(angle)
    return stage + shaping, {"stage": stage, "shaping": shaping}
