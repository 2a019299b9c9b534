# Eureka style: torso uprightness from the quaternion, torch.where for the
# healthy band and a normalized velocity direction.
# task: humanoid
# expect: ok
import torch
import torch.nn.functional as F


def compute_reward(torso_orientation, torso_velocity, torso_z, joint_velocities):
    up_temp = 2.0
    heading_temp = 0.5
    w, x, y, z = torso_orientation[0], torso_orientation[1], torso_orientation[2], torso_orientation[3]
    # z component of the torso's up axis, 1 when upright
    up_proj = 1.0 - 2.0 * (x * x + y * y)
    up_reward = torch.exp(up_temp * (up_proj - 1.0))

    direction = F.normalize(torso_velocity, dim=-1)
    heading_reward = torch.exp(-heading_temp * (1.0 - direction[0]))

    healthy = torch.where((torso_z > 1.0) & (torso_z < 2.0), torch.ones_like(torso_z), -torch.ones_like(torso_z))
    joint_cost = 0.001 * torch.norm(joint_velocities, p=2, dim=-1) ** 2

    reward = up_reward + heading_reward + healthy - joint_cost
    return reward, {"up_reward": up_reward, "heading_reward": heading_reward,
                    "healthy": healthy, "joint_cost": joint_cost}
