# Box 18 of the REvolve paper (appendix G.1.3): the best Adroit door reward
# of REvolve Auto, typed in again by hand.
# task: door
# expect: ok
# Adaptations: none to the code; `import numpy as np` is added and the
# comments the PDF wrapped are joined. observation[-2] and observation[-1]
# are the last two of the door schema's 39 observation values.
import numpy as np


def compute_reward(observation: np.ndarray) -> (float, dict):
    # Defining temperature parameters for the transformations
    temp_position = 0.1  # Temperature for position reward transformation
    temp_door_open = 0.05  # Temperature for door open reward transformation

    # Extract necessary components from the observation
    position_reward = observation[-2]  # Assuming last but one value corresponds to positional info
    door_open_reward = observation[-1]  # Assuming last value indicates door being open or not

    # Apply transformations with temperature parameters
    transformed_position_reward = np.exp(temp_position * position_reward) - 1  # Subtracting 1 to ensure a baseline of 0
    transformed_door_open_reward = np.exp(temp_door_open * door_open_reward) - 1

    # Calculate total reward
    total_reward = transformed_position_reward + transformed_door_open_reward

    # Constructing the dictionary of individual reward components
    reward_components = {
        'position_reward': transformed_position_reward,
        'door_open_reward': transformed_door_open_reward
    }

    return total_reward, reward_components
