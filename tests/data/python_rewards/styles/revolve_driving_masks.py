# REvolve style with numpy masks: counting hard steering commands, where,
# any and count_nonzero on the steering history.
# task: driving
# expect: ok
import numpy as np


def compute_reward(speed, action_list, distance):
    hard = np.abs(action_list) > 0.5
    hard_count = np.sum(hard)
    softened = np.where(hard, 0.5 * np.sign(action_list), action_list)
    jerk_penalty = -0.1 * np.count_nonzero(np.abs(np.diff(action_list)) > 0.3)
    steering_reward = 1.0 - np.mean(np.abs(softened)) - 0.05 * hard_count
    blocked = np.any(action_list > 0.7) and distance < 6.0
    speed_reward = np.exp(-abs(speed - 9.75)) if not blocked else -0.5
    return steering_reward + jerk_penalty + speed_reward, {
        "steering_reward": steering_reward,
        "jerk_penalty": jerk_penalty,
        "speed_reward": speed_reward,
    }
