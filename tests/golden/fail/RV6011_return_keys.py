# `revolvec import`: two returns with different components.
# task: driving
# expect: RV6011 at 7
def compute_reward(speed, collision):
    if collision:
        return -10.0, {"crash": -10.0}
    return speed, {"speed": speed}
