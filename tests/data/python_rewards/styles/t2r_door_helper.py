# Text2Reward style: numpy, a helper function defined in the file (inlined
# by the importer), staged terms.
# task: door
# expect: ok
import numpy as np


def distance(a, b):
    return np.linalg.norm(a - b)


def compute_reward(palm_position, handle_position, door_hinge_angle, latch_angle, joint_velocities):
    reach_dist = distance(palm_position, handle_position)
    reach_reward = -reach_dist
    latch_reward = 0.5 * np.clip(latch_angle / 1.5, 0.0, 1.0)
    if reach_dist < 0.05:
        open_reward = 2.0 * np.clip(door_hinge_angle / 1.57, 0.0, 1.0)
    else:
        open_reward = 0.0
    velocity_penalty = -1e-4 * np.sum(np.square(joint_velocities))
    reward = reach_reward + latch_reward + open_reward + velocity_penalty
    return reward, {"reach_reward": reach_reward, "latch_reward": latch_reward,
                    "open_reward": open_reward, "velocity_penalty": velocity_penalty}
