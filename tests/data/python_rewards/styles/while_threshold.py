# Untranslatable: a while loop searching for a threshold.
# task: pendulum
# expect: RV6004 at 10
import math


def compute_reward(pole_angle, cart_position):
    level = 0
    threshold = 1.0
    while abs(pole_angle) < threshold and level < 5:
        level += 1
        threshold /= 2
    return level - abs(cart_position), {"level": level, "centre": -abs(cart_position)}
