# Eureka style, untranslatable: training code indexes a batch of
# environments (`observation[:, 22]`); a reward program sees one.
# task: humanoid
# expect: RV6010 at 10
import torch


def compute_reward(observation, action):
    speed_temp = 0.1
    forward = torch.exp(speed_temp * observation[:, 22]) - 1.0
    control = 0.1 * torch.sum(action ** 2, dim=-1)
    return forward - control, {"forward": forward, "control": control}
