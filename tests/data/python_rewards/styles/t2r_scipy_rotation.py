# Text2Reward style, untranslatable: a library besides numpy, torch and math.
# task: humanoid
# expect: RV6008 at 5
import numpy as np
from scipy.spatial.transform import Rotation


def compute_reward(torso_orientation, x_velocity):
    w, x, y, z = torso_orientation
    tilt = Rotation.from_quat([x, y, z, w]).magnitude()
    return x_velocity - tilt, {"forward": x_velocity, "tilt": -tilt}
