# `revolvec import`: a library the reward language cannot stand in for.
# task: door
# expect: RV6008 at 4
import scipy.spatial
def compute_reward(palm_position, handle_position):
    d = scipy.spatial.distance.euclidean(palm_position, handle_position)
    return -d, {"reach": -d}
