# Box 16 of the REvolve paper (appendix G.1.2): the best humanoid reward of
# REvolve Auto, typed in again by hand.
# task: humanoid
# expect: ok
# Adaptations: none to the code; `import numpy as np` is added, the comments
# the PDF wrapped are joined, and the wrapped argument of np.exp is put back
# in one pair of parentheses as printed.
import numpy as np


def compute_reward(observation: np.ndarray) -> (float, dict):
    # Constants and Parameters
    speed_reward_temp = 0.1
    health_penalty_temp = 0.01
    orientation_reward_temp = 0.1
    health_threshold = 0.8  # Assumed threshold for the health component before penalties kick in more aggressively

    # Extracting necessary components from observation for computation
    z_position = observation[0]  # Assuming first value represents torso z-position
    speed = observation[22]  # Assuming this represents the forwards velocity

    # Speed Reward Component: Encourages forward movement
    speed_reward = speed * np.exp(speed_reward_temp * speed)

    # Health Penalty Component: Penalizes unhealthy states less aggressively
    is_unhealthy = 1 if z_position < 1.0 or z_position > 2.0 else 0
    health_penalty = -np.exp(health_penalty_temp * is_unhealthy * (2.0 - z_position) if
                             z_position < health_threshold else health_penalty_temp * is_unhealthy * 0.5)

    # Orientation Reward Component: Encourages maintaining upright torso orientation
    x_orientation, y_orientation = observation[1], observation[2]  # Assumed orientation metrics
    orientation_reward = (1 - x_orientation**2 - y_orientation**2) * np.exp(
        orientation_reward_temp * (1 - x_orientation**2 - y_orientation**2))

    # Total Reward Calculation
    total_reward = speed_reward + health_penalty + orientation_reward

    # Reward Components Dictionary
    reward_components = {
        'speed_reward': speed_reward,
        'health_penalty': health_penalty,
        'orientation_reward': orientation_reward
    }

    return total_reward, reward_components
