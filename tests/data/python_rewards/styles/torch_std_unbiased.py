# torch's std and var divide by N - 1 unless told otherwise; numpy's divide
# by N. The importer writes the sample formula out for the first.
# task: driving
# expect: ok
import torch


def compute_reward(action_list, speed):
    sample_std = torch.std(action_list)
    population_var = action_list.var(unbiased=False)
    smooth = torch.exp(-sample_std / 0.1)
    steady = -population_var
    moving = torch.sigmoid(speed - 4.5)
    return smooth + steady + moving, {"smooth": smooth, "steady": steady, "moving": moving}
