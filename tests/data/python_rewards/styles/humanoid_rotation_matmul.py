# A rotation matrix written out from the torso quaternion (w, x, y, z) and
# applied with `@`: the up axis of the torso in the world frame.
# task: humanoid
# expect: ok
import numpy as np


def compute_reward(torso_orientation, x_velocity, torso_angular_velocity):
    w, x, y, z = torso_orientation[0], torso_orientation[1], torso_orientation[2], torso_orientation[3]
    rotation = np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])
    up = rotation @ np.array([0.0, 0.0, 1.0])
    upright = np.dot(up, np.array([0.0, 0.0, 1.0]))
    wobble = np.linalg.norm(np.cross(up, torso_angular_velocity))
    return 1.25 * x_velocity + upright - 0.1 * wobble, {
        "forward": 1.25 * x_velocity, "upright": upright, "wobble": -0.1 * wobble}
