# Box 15 of the REvolve paper (appendix G.1.2): the best humanoid reward of
# REvolve, typed in again by hand.
# task: humanoid
# expect: ok
# Adaptations: none to the code; `import numpy as np` is added and the
# comments the PDF wrapped are joined. The function reads `observation`,
# which the humanoid schema declares as float[376].
import numpy as np


def compute_reward(observation: np.array) -> (float, dict):
    # Constants and Parameters
    speed_temp = 0.1
    orientation_temp = 0.05
    health_temp = 1.0

    # Extract relevant components from the observation
    speed = observation[22]  # x-velocity component for reward
    z_position = observation[0]  # z-coordinate of the torso
    orientation = observation[1:5]  # orientation of the torso (x, y, z, w)

    # Reward Components
    speed_reward = np.exp(speed * speed_temp) - 1  # Encourage forward movement, exponentially
    orientation_penalty = -np.var(orientation) * orientation_temp  # Penalize variance in orientation to encourage stability
    health_penalty = 0 if 1.0 < z_position < 2.0 else -np.exp(-abs(z_position - 1.5) *
        health_temp)  # Penalty for unhealthy z-position

    # Total Reward Calculation
    total_reward = speed_reward + orientation_penalty + health_penalty

    reward_components = {
        'speed_reward': speed_reward,
        'orientation_penalty': orientation_penalty,
        'health_penalty': health_penalty
    }

    return total_reward, reward_components
