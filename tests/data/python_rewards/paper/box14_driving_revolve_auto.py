# Box 14 of the REvolve paper (appendix G.1.1): the best driving reward of
# REvolve Auto, typed in again by hand.
# task: driving
# expect: ok
# Adaptations: none to the code. The typing/numpy imports are added, and the
# lines the PDF wrapped (the conditional expression of the collision
# penalty, two comments) are joined back together.
from typing import Dict, Tuple

import numpy as np


def compute_reward(curr_x: float, curr_y: float, speed: float, collision: bool,
                   action_list: list, total_step_counter: int, episode_step_counter: int, min_pos:
                   float, distance: float) -> Tuple[float, Dict[str, float]]:
    # Define temperature parameters for reward transformations
    temp_collision = 5.0
    temp_inactivity = 10.0
    temp_centering = 2.0
    temp_speed = 2.0
    temp_smoothness = 1.0
    temp_proximity = 2.0

    # Initialize the total reward and reward components dictionary
    reward_components = {
        'collision_penalty': 0,
        'inactivity_penalty': 0,
        'lane_centering_bonus': 0,
        'speed_regulation_bonus': 0,
        'smooth_driving_bonus': 0,
        'front_distance_bonus': 0
    }

    # Penalty for collisions
    reward_components['collision_penalty'] = np.exp(-temp_collision) if collision else 0

    # Penalty for inactivity
    inactivity_threshold = 4.5
    if speed < inactivity_threshold and not collision:
        reward_components['inactivity_penalty'] = np.exp(-temp_inactivity * (
            inactivity_threshold - speed))

    # Lane centering bonus
    max_distance_from_center = 2.0  # adaptable based on road width
    reward_components['lane_centering_bonus'] = np.exp(-temp_centering * min_pos)

    # Speed regulation bonus
    ideal_speed = (9.0 + 10.5) / 2
    speed_range = 10.5 - 9.0
    reward_components['speed_regulation_bonus'] = np.exp(-temp_speed * (abs(speed -
        ideal_speed) / speed_range))

    # Smooth driving bonus
    max_steering_variance = 0.1  # configured to the acceptable steering variance for full bonus
    smoothness_factor = np.std(action_list)
    reward_components['smooth_driving_bonus'] = np.exp(-temp_smoothness * (
        smoothness_factor / max_steering_variance))

    # Front distance bonus
    max_distance_view = 20
    reward_components['front_distance_bonus'] = np.clip(distance / max_distance_view,
        0, 1)

    # Sum the individual rewards for the total reward
    total_reward = sum(reward_components.values())

    # Ensure penalties take precedence
    if collision or speed < inactivity_threshold:
        total_reward = -1  # Apply max negative reward for collision or inactivity

    # Normalize the total reward to lie between -1 and 1
    total_reward = np.clip(total_reward, -1, 1)

    return total_reward, reward_components
