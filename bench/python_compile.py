"""Baseline for the front-end table: what the Python-based method does with
an LLM's reward before training starts, compile the source and define the
function (no type check; errors surface when the reward is first called).
Prints the median and 95th percentile in microseconds for box 13's source."""
import statistics
import sys
import time

SOURCE = '''
def compute_reward(curr_x, curr_y, speed, collision, min_pos, action_list):
    collision_penalty = -100
    inactivity_penalty = -10
    speed_reward_weight = 2.0
    position_reward_weight = 1.0
    smoothness_reward_weight = 0.5
    speed_temp = 0.5
    position_temp = 0.1
    smoothness_temp = 0.1
    reward_components = {"collision_penalty": 0, "inactivity_penalty": 0,
        "speed_reward": 0, "position_reward": 0, "smoothness_reward": 0}
    if collision:
        reward_components["collision_penalty"] = collision_penalty
    if speed < 4.5:
        reward_components["inactivity_penalty"] = inactivity_penalty
    if 9.0 <= speed <= 10.5:
        speed_score = 1 - np.abs(speed - 9.75) / 1.75
    else:
        speed_score = -1
    reward_components["speed_reward"] = speed_reward_weight * (1 / (1 + np.exp(-speed_score / speed_temp)))
    position_score = np.exp(-min_pos / position_temp)
    reward_components["position_reward"] = position_reward_weight * position_score
    steering_smoothness = -np.std(action_list)
    reward_components["smoothness_reward"] = smoothness_reward_weight * np.exp(steering_smoothness / smoothness_temp)
    total_reward = 0
    if reward_components["collision_penalty"] < 0:
        total_reward = reward_components["collision_penalty"]
    elif reward_components["inactivity_penalty"] < 0:
        total_reward = reward_components["inactivity_penalty"]
    else:
        total_reward = sum(reward_components.values())
    total_reward = np.clip(total_reward, -1, 1)
    return total_reward, reward_components
'''

def once():
    t0 = time.perf_counter()
    namespace = {}
    exec(compile(SOURCE, "reward.py", "exec"), namespace)
    return (time.perf_counter() - t0) * 1e6

n = int(sys.argv[1]) if len(sys.argv) > 1 else 2000
once()
samples = sorted(once() for _ in range(n))
print(f"{statistics.median(samples):.0f} {samples[int(0.95 * (n - 1))]:.0f}")
