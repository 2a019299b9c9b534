# REvolve style, untranslatable: the previous speed kept in a global between
# calls (a reward program sees one step).
# task: driving
# expect: RV6005 at 11
import numpy as np

previous_speed = 0.0


def compute_reward(speed, min_pos):
    global previous_speed
    acceleration = speed - previous_speed
    previous_speed = speed
    comfort = np.exp(-abs(acceleration))
    position = np.exp(-min_pos)
    return comfort + position, {"comfort": comfort, "position": position}
