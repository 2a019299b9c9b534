# Eureka style, untranslatable: a method of the environment reading the
# simulator's state through `self`.
# task: humanoid
# expect: RV6006 at 10
import torch


def compute_reward(self, x_velocity):
    forward = 1.25 * x_velocity
    height = self.sim.data.qpos[2]
    alive = torch.where(height > 1.0, 5.0, 0.0)
    return forward + alive, {"forward": forward, "alive": alive}
