# Text2Reward style, untranslatable: a helper that the file does not define
# (it lived in the benchmark's utility module).
# task: door
# expect: RV6007 at 10
import numpy as np


def compute_reward(palm_position, handle_position, door_hinge_angle):
    reach = -np.linalg.norm(palm_position - handle_position)
    grasp = compute_grasp_quality(palm_position, handle_position)
    return reach + grasp + door_hinge_angle, {"reach": reach, "grasp": grasp}
