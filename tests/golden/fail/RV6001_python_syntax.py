# `revolvec import`: text pasted from a PDF, the comment's second line broken off.
# task: driving
# expect: RV6001 at 7
def compute_reward(speed):
    speed_score = 1 - abs(speed - 9.75) / 1.75  # Centering and normalizing
    around the average of optimal speed range
    return speed_score, {"speed_score": speed_score}
