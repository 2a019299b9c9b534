# Box 17 of the REvolve paper (appendix G.1.3): the best Adroit door reward
# of REvolve, typed in again by hand.
# task: door
# expect: ok
# Adaptations: none to the code; `import numpy as np` is added, and the
# conditional expression of door_hinge_reward, which the PDF wrapped before
# its `if`, is joined back onto one statement. The parameters are the door
# schema's observation, joint_velocities and joint_forces (the last two unused).
import numpy as np


def compute_reward(observation, joint_velocities, joint_forces):
    # Example observables
    goal_pos = observation[28]  # Using door_pos as an approximation for the goal position
    palm_to_handle = np.linalg.norm(observation[35:38])  # Magnitude of vector from palm to handle
    door_hinge_angle = observation[28]
    completion_threshold = 1.35  # radians, as per task success definition

    # Parameters
    dist_temp = 10.0  # Temperature parameter for distance cost transformation
    hinge_temp = 5.0  # Temperature parameter for hinge reward transformation

    # Components mutation: Distance cost modification with exponential decay
    dist_cost = -np.exp(-palm_to_handle / dist_temp)

    # Door hinge reward: reward for rotating the door handle
    door_hinge_reward = np.exp((door_hinge_angle - completion_threshold) / hinge_temp) \
        if door_hinge_angle < completion_threshold else 1.0

    # Checking if the door is sufficiently opened to consider the episode a success
    if door_hinge_angle >= completion_threshold:
        completion_bonus = 100.0  # Significant bonus for completing the task
    else:
        completion_bonus = 0.0

    # Total reward calculation
    total_reward = dist_cost + door_hinge_reward + completion_bonus

    # Returning the total reward and the individual components as a dictionary
    return total_reward, {'dist_cost': dist_cost, 'door_hinge_reward':
                          door_hinge_reward, 'completion_bonus': completion_bonus}
