# Eureka style: a loop over a constant range (unrolled by the importer) and
# math on indexed elements.
# task: door
# expect: ok
import torch


def compute_reward(palm_position, handle_position, door_hinge_angle):
    dist_sq = 0.0
    for i in range(3):
        dist_sq += (palm_position[i] - handle_position[i]) ** 2
    dist = torch.sqrt(dist_sq)
    temperature = 0.2
    reach = torch.exp(-dist / temperature)
    opening = torch.tanh(door_hinge_angle)
    return reach + opening, {"reach": reach, "opening": opening}
