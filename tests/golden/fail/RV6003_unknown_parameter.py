# `revolvec import`: a parameter that is not a variable of the schema.
# task: driving
# expect: RV6003 at 5
import numpy as np
def compute_reward(speed, min_position):
    return np.exp(-min_position) + speed, {"position": np.exp(-min_position)}
