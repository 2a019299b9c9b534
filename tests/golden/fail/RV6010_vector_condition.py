# `revolvec import`: the truth value of a vector.
# task: driving
# expect: RV6010 at 5
def compute_reward(action_list, speed):
    if action_list > 0.5:
        penalty = -1.0
    else:
        penalty = 0.0
    return speed + penalty, {"penalty": penalty}
