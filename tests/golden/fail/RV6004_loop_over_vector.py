# `revolvec import`: a loop over the elements of a vector.
# task: driving
# expect: RV6004 at 6
def compute_reward(action_list):
    energy = 0.0
    for a in action_list:
        energy += a * a
    return -energy, {"energy": -energy}
