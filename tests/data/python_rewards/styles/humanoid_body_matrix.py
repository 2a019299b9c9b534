# Bodies as a matrix: the 14 bodies' velocities (angular, linear) reshaped
# to float[14, 6], per-body speeds with norm(axis=1), a mean over bodies.
# task: humanoid
# expect: ok
import numpy as np


def compute_reward(com_velocity, x_velocity, torso_z):
    velocities = com_velocity.reshape(14, 6)
    linear_speeds = np.linalg.norm(velocities[:, 3:6], axis=1)
    spin = np.mean(np.abs(velocities[:, 0:3]), axis=0)
    spread = np.std(linear_speeds)
    forward = 1.25 * x_velocity
    coordination = np.exp(-spread / 0.5)
    spin_cost = -0.01 * np.sum(spin)
    healthy = 5.0 if 1.0 < torso_z < 2.0 else 0.0
    return forward + coordination + spin_cost + healthy, {
        "forward": forward, "coordination": coordination, "spin_cost": spin_cost, "healthy": healthy}
