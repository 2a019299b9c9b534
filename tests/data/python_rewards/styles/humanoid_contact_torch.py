# Eureka style contact cost: the external contact forces as float[14, 6]
# through view(), squared and clamped as in Gymnasium's humanoid.
# task: humanoid
# expect: ok
import torch


def compute_reward(external_contact_forces, x_velocity, action):
    forces = external_contact_forces.view(14, 6)
    contact_cost = 5e-7 * torch.sum(torch.square(forces))
    contact_cost = torch.clamp(contact_cost, min=-float(1e9), max=10.0)
    ctrl_cost = 0.1 * torch.sum(torch.square(action))
    forward = 1.25 * x_velocity
    body_max = torch.amax(torch.abs(forces), dim=1)
    impact = -0.001 * torch.max(body_max)
    return forward - ctrl_cost - contact_cost + impact, {
        "forward": forward, "ctrl_cost": -ctrl_cost, "contact_cost": -contact_cost, "impact": impact}
