# REvolve style: module-level constants and temperatures, a sigmoid written
# out, tanh, np.diff of the steering history, clip and a precedence rule.
# task: driving
# expect: ok
import numpy as np

SPEED_TEMP = 0.5
SMOOTH_TEMP = 0.2
V_MIN, V_MAX = 9.0, 10.5


def compute_reward(speed, collision, min_pos, action_list, distance):
    mid = (V_MIN + V_MAX) / 2
    speed_score = 1 - abs(speed - mid) / (V_MAX - V_MIN)
    speed_reward = 1 / (1 + np.exp(-speed_score / SPEED_TEMP))
    steering_changes = np.abs(np.diff(action_list))
    smooth_reward = np.exp(-np.mean(steering_changes) / SMOOTH_TEMP)
    centre_reward = 1.0 - np.tanh(min_pos)
    gap_reward = np.clip((distance - 6.0) / 14.0, -1.0, 0.0)
    total = speed_reward + 0.5 * smooth_reward + centre_reward + gap_reward
    if collision:
        total = -1.0
    return np.clip(total, -1.0, 3.0), {
        "speed_reward": speed_reward,
        "smooth_reward": smooth_reward,
        "centre_reward": centre_reward,
        "gap_reward": gap_reward,
    }
