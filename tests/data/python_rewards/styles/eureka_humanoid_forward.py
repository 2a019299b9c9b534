# Eureka style: a torch reward for running forward, with temperatures,
# exp-shaped terms, a clamp and the squared action as the control cost.
# task: humanoid
# expect: ok
from typing import Dict, Tuple

import torch
from torch import Tensor


@torch.jit.script
def compute_reward(x_velocity: Tensor, torso_z: Tensor, action: Tensor) -> Tuple[Tensor, Dict[str, Tensor]]:
    velocity_temperature: float = 0.25
    height_temperature: float = 0.5
    target_height = 1.3

    forward_reward = torch.exp(velocity_temperature * torch.clamp(x_velocity, min=-2.0, max=8.0)) - 1.0
    height_reward = torch.exp(-torch.abs(torso_z - target_height) / height_temperature)
    action_penalty = -0.05 * torch.sum(action ** 2, dim=-1)
    alive_bonus = torch.where(torso_z > 1.0, 0.5, 0.0)

    total_reward = forward_reward + height_reward + action_penalty + alive_bonus
    reward_dict = {
        "forward_reward": forward_reward,
        "height_reward": height_reward,
        "action_penalty": action_penalty,
    }
    return total_reward, reward_dict
