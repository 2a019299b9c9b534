# A numpy door reward that says when the task is solved: the `success` key
# becomes the program's success output.
# task: door
# expect: ok
import numpy as np


def compute_reward(palm_to_handle, door_hinge_angle, latch_angle):
    reach = np.exp(-np.linalg.norm(palm_to_handle) / 0.1)
    unlatched = latch_angle > 1.0
    opening = np.clip(door_hinge_angle, 0.0, 1.57) / 1.57 if unlatched else 0.0
    success = bool(door_hinge_angle > 1.35)
    bonus = 10.0 if success else 0.0
    return reach + opening + bonus, {"reach": reach, "opening": opening, "bonus": bonus, "success": success}
