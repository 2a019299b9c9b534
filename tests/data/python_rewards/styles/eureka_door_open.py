# Eureka style: a torch door reward with a distance term, a hinge term, a
# success bonus through torch.where and a success flag in the dictionary.
# task: door
# expect: ok
import torch


def compute_reward(palm_to_handle, door_hinge_angle, door_hinge_velocity, action):
    dist_temp = 0.1
    hinge_temp = 0.5
    success_angle = 1.35

    handle_dist = torch.norm(palm_to_handle, p=2, dim=-1)
    reach_reward = torch.exp(-handle_dist / dist_temp)
    hinge_reward = 1.0 - torch.exp(-door_hinge_angle.clamp(min=0.0) / hinge_temp)
    bonus = torch.where(door_hinge_angle > success_angle, torch.tensor(5.0, dtype=torch.float64),
                        torch.tensor(0.0, dtype=torch.float64))
    smooth = -0.01 * torch.abs(door_hinge_velocity)
    effort = -1e-3 * action.pow(2).sum()

    total = reach_reward + 2.0 * hinge_reward + bonus + smooth + effort
    return total, {
        "reach_reward": reach_reward,
        "hinge_reward": hinge_reward,
        "bonus": bonus,
        "smooth": smooth,
        "effort": effort,
        "success": door_hinge_angle > success_angle,
    }
