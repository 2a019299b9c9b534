# Box 13 of the REvolve paper (appendix G.1.1): the best reward REvolve found
# for autonomous driving, typed in again by hand.
# task: driving
# expect: ok
# Adaptations: none to the code. The typing imports the printed signature
# needs are added; the comments the PDF wrapped onto their own lines are
# joined back onto their statements.
from typing import Dict, List, Tuple

import numpy as np


def compute_reward(curr_x: float,
                   curr_y: float,
                   speed: float,
                   collision: bool,
                   min_pos: float,
                   action_list: List[float]) -> Tuple[float, Dict[str, float]]:

    # Parameters to tweak the importance of different reward components
    collision_penalty = -100
    inactivity_penalty = -10
    speed_reward_weight = 2.0
    position_reward_weight = 1.0
    smoothness_reward_weight = 0.5

    # Adjusted temperature parameters for score transformation
    speed_temp = 0.5  # Increased temperature for speed_reward
    position_temp = 0.1
    smoothness_temp = 0.1

    reward_components = {
        "collision_penalty": 0,
        "inactivity_penalty": 0,
        "speed_reward": 0,
        "position_reward": 0,
        "smoothness_reward": 0
    }

    # Penalize for collision
    if collision:
        reward_components["collision_penalty"] = collision_penalty

    # Penalize for inactivity (speed too close to zero)
    if speed < 4.5:  # Adjusted threshold for inactivity
        reward_components["inactivity_penalty"] = inactivity_penalty

    # Reward for maintaining an optimal speed range
    if 9.0 <= speed <= 10.5:
        speed_score = 1 - np.abs(speed - 9.75) / 1.75  # Centering and normalizing around the average of optimal speed range
    else:
        speed_score = -1
    # Use a sigmoid function to smoothly transform the speed score and constrain it
    reward_components["speed_reward"] = speed_reward_weight * (1 / (1 + np.exp(-speed_score / speed_temp)))

    # Reward for being close to the center of the road
    position_score = np.exp(-min_pos / position_temp)
    reward_components["position_reward"] = position_reward_weight * position_score

    # Reward for smooth driving (small variations in consecutive steering actions)
    steering_smoothness = -np.std(action_list)
    reward_components["smoothness_reward"] = smoothness_reward_weight * np.exp(steering_smoothness / smoothness_temp)

    # Calculate total reward, giving precedence to penalties
    total_reward = 0
    if reward_components["collision_penalty"] < 0:
        total_reward = reward_components["collision_penalty"]
    elif reward_components["inactivity_penalty"] < 0:
        total_reward = reward_components["inactivity_penalty"]
    else:
        total_reward = sum(reward_components.values())

    # Ensure the total reward is within a reasonable range
    total_reward = np.clip(total_reward, -1, 1)

    return total_reward, reward_components
