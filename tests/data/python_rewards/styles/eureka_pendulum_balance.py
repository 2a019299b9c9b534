# Eureka style: balancing the pole, cosine of the angle, clamped velocities
# and math constants.
# task: pendulum
# expect: ok
import math

import torch


def compute_reward(pole_angle, pole_angular_velocity, cart_position, cart_velocity, action):
    angle_temp = 0.3
    upright = (torch.cos(pole_angle) + 1.0) / 2.0
    angle_reward = torch.exp(-torch.abs(torch.atan2(torch.sin(pole_angle), torch.cos(pole_angle))) / (math.pi * angle_temp))
    spin_penalty = -0.1 * torch.clamp(pole_angular_velocity ** 2, max=25.0)
    centre_penalty = -0.05 * torch.square(cart_position) - 0.01 * cart_velocity.abs()
    effort = -0.001 * torch.sum(action * action)
    reward = upright * angle_reward + spin_penalty + centre_penalty + effort
    return reward, {"upright": upright, "angle_reward": angle_reward, "spin_penalty": spin_penalty,
                    "centre_penalty": centre_penalty, "effort": effort}
