"""Reference values for the paper's reward functions, computed by the printed
Python itself (appendix G, boxes 13-18, with the text extraction's broken
line wraps repaired and nothing else changed), plus the expert rewards of
appendix C written from their equations.

Writes tests/data/paper_rewards.json: for each reward, a few hundred random
inputs (with edge values at the branch boundaries) and the total and
components Python returns. The C++ test (tests/unit/paper_rewards_test.cpp)
evaluates examples/paper/*.rv on the same inputs with both engines.

Run with Debian's Python and numpy:  /usr/bin/python3 tests/python/paper_rewards.py
"""
import json
import math
import os
import random
import sys

import numpy as np

# ----------------------------------------------------------------- box 13


def box13(curr_x, curr_y, speed, collision, min_pos, action_list):
    collision_penalty = -100
    inactivity_penalty = -10
    speed_reward_weight = 2.0
    position_reward_weight = 1.0
    smoothness_reward_weight = 0.5
    speed_temp = 0.5
    position_temp = 0.1
    smoothness_temp = 0.1
    reward_components = {
        "collision_penalty": 0,
        "inactivity_penalty": 0,
        "speed_reward": 0,
        "position_reward": 0,
        "smoothness_reward": 0
    }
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

# ----------------------------------------------------------------- box 14


def box14(curr_x, curr_y, speed, collision, action_list, total_step_counter,
          episode_step_counter, min_pos, distance):
    temp_collision = 5.0
    temp_inactivity = 10.0
    temp_centering = 2.0
    temp_speed = 2.0
    temp_smoothness = 1.0
    temp_proximity = 2.0
    reward_components = {
        'collision_penalty': 0,
        'inactivity_penalty': 0,
        'lane_centering_bonus': 0,
        'speed_regulation_bonus': 0,
        'smooth_driving_bonus': 0,
        'front_distance_bonus': 0
    }
    reward_components['collision_penalty'] = np.exp(-temp_collision) if collision else 0
    inactivity_threshold = 4.5
    if speed < inactivity_threshold and not collision:
        reward_components['inactivity_penalty'] = np.exp(-temp_inactivity * (
            inactivity_threshold - speed))
    max_distance_from_center = 2.0
    reward_components['lane_centering_bonus'] = np.exp(-temp_centering * min_pos)
    ideal_speed = (9.0 + 10.5) / 2
    speed_range = 10.5 - 9.0
    reward_components['speed_regulation_bonus'] = np.exp(-temp_speed * (abs(speed -
        ideal_speed) / speed_range))
    max_steering_variance = 0.1
    smoothness_factor = np.std(action_list)
    reward_components['smooth_driving_bonus'] = np.exp(-temp_smoothness * (
        smoothness_factor / max_steering_variance))
    max_distance_view = 20
    reward_components['front_distance_bonus'] = np.clip(distance / max_distance_view,
        0, 1)
    total_reward = sum(reward_components.values())
    if collision or speed < inactivity_threshold:
        total_reward = -1
    total_reward = np.clip(total_reward, -1, 1)
    return total_reward, reward_components

# ----------------------------------------------------------------- box 12 (mutation of box 14)


def box12(curr_x, curr_y, speed, collision, action_list, total_step_counter,
          episode_step_counter, min_pos, distance):
    total, c = box14(curr_x, curr_y, speed, collision, action_list, total_step_counter,
                     episode_step_counter, min_pos, distance)
    temp_smoothness = 1.0
    max_steering_variance = 0.1
    smoothness_factor = np.std(action_list)
    c['smooth_driving_bonus'] = np.exp(-temp_smoothness * (
        smoothness_factor**2 / max_steering_variance**2))
    total_reward = sum(c.values())
    if collision or speed < 4.5:
        total_reward = -1
    return np.clip(total_reward, -1, 1), c

# ----------------------------------------------------------------- box 15


def box15(observation):
    speed_temp = 0.1
    orientation_temp = 0.05
    health_temp = 1.0
    speed = observation[22]
    z_position = observation[0]
    orientation = observation[1:5]
    speed_reward = np.exp(speed * speed_temp) - 1
    orientation_penalty = -np.var(orientation) * orientation_temp
    health_penalty = 0 if 1.0 < z_position < 2.0 else -np.exp(-abs(z_position - 1.5) * health_temp)
    total_reward = speed_reward + orientation_penalty + health_penalty
    reward_components = {
        'speed_reward': speed_reward,
        'orientation_penalty': orientation_penalty,
        'health_penalty': health_penalty
    }
    return total_reward, reward_components

# ----------------------------------------------------------------- box 16


def box16(observation):
    speed_reward_temp = 0.1
    health_penalty_temp = 0.01
    orientation_reward_temp = 0.1
    health_threshold = 0.8
    z_position = observation[0]
    speed = observation[22]
    speed_reward = speed * np.exp(speed_reward_temp * speed)
    is_unhealthy = 1 if z_position < 1.0 or z_position > 2.0 else 0
    health_penalty = -np.exp(health_penalty_temp * is_unhealthy * (2.0 - z_position) if
                             z_position < health_threshold else health_penalty_temp * is_unhealthy * 0.5)
    x_orientation, y_orientation = observation[1], observation[2]
    orientation_reward = (1 - x_orientation**2 - y_orientation**2) * np.exp(
        orientation_reward_temp * (1 - x_orientation**2 - y_orientation**2))
    total_reward = speed_reward + health_penalty + orientation_reward
    reward_components = {
        'speed_reward': speed_reward,
        'health_penalty': health_penalty,
        'orientation_reward': orientation_reward
    }
    return total_reward, reward_components

# ----------------------------------------------------------------- box 17


def box17(observation, joint_velocities, joint_forces):
    goal_pos = observation[28]
    palm_to_handle = np.linalg.norm(observation[35:38])
    door_hinge_angle = observation[28]
    completion_threshold = 1.35
    dist_temp = 10.0
    hinge_temp = 5.0
    dist_cost = -np.exp(-palm_to_handle / dist_temp)
    door_hinge_reward = np.exp((door_hinge_angle - completion_threshold) / hinge_temp) \
        if door_hinge_angle < completion_threshold else 1.0
    if door_hinge_angle >= completion_threshold:
        completion_bonus = 100.0
    else:
        completion_bonus = 0.0
    total_reward = dist_cost + door_hinge_reward + completion_bonus
    return total_reward, {'dist_cost': dist_cost, 'door_hinge_reward':
                          door_hinge_reward, 'completion_bonus': completion_bonus}

# ----------------------------------------------------------------- box 18


def box18(observation):
    temp_position = 0.1
    temp_door_open = 0.05
    position_reward = observation[-2]
    door_open_reward = observation[-1]
    transformed_position_reward = np.exp(temp_position * position_reward) - 1
    transformed_door_open_reward = np.exp(temp_door_open * door_open_reward) - 1
    total_reward = transformed_position_reward + transformed_door_open_reward
    reward_components = {
        'position_reward': transformed_position_reward,
        'door_open_reward': transformed_door_open_reward
    }
    return total_reward, reward_components

# ----------------------------------------------------------------- appendix C (from the equations)


def expert_driving(speed, min_pos, distance, action_list):
    delta, beta, v_min, v_max, dis_safe, gamma = 0.2, 0.25, 9.0, 10.5, 6.0, 0.5
    c_pos, c_sm, c_speed, c_sensor = 0.44, 0.76, 0.98, 0.48
    r_pos = math.exp(-delta * (min_pos ** 2 - beta))
    if speed < v_min:
        r_speed = -abs(speed - v_min) / v_min
    elif speed > v_max:
        r_speed = -abs(speed - v_max) / speed
    else:
        r_speed = 1.0
    r_sensor = -(dis_safe - distance) / dis_safe if distance < dis_safe else 0.5
    r_sm = -gamma * np.std(action_list)
    total = c_pos * r_pos + c_sm * r_sm + c_speed * r_speed + c_sensor * r_sensor
    return total, {'r_pos': r_pos, 'r_speed': r_speed, 'r_sensor': r_sensor, 'r_sm': r_sm}


def expert_humanoid(x_velocity, torso_z, action):
    w_fwd, w_ctrl = 1.25, 0.1
    forward = 2.5 * w_fwd * x_velocity
    healthy = 15.0 if 1.0 < torso_z < 2.0 else 0.0
    control = 0.5 * w_ctrl * float(np.sum(np.square(action)))
    return forward + healthy - control, {'forward_reward': forward, 'healthy_reward': healthy,
                                         'control_cost': control}


def expert_door(palm_to_handle, door_hinge_angle, joint_velocities):
    handle = 0.1 * float(np.linalg.norm(palm_to_handle))
    door = -0.1 * (door_hinge_angle - 1.57) ** 2
    velocity = -1e-5 * float(np.sum(np.square(joint_velocities)))
    bonus = ((2.0 if door_hinge_angle > 0.2 else 0.0) + (8.0 if door_hinge_angle > 1.0 else 0.0)
             + (10.0 if door_hinge_angle > 1.35 else 0.0))
    components = {'handle_reward': handle, 'door_reward': door, 'velocity_penalty': velocity,
                  'bonus': bonus}
    return handle + door + velocity + bonus, components

# ----------------------------------------------------------------- inputs


def short(x):
    """Six significant digits keep the data file small; any value will do."""
    return float(f'{x:.6g}')


def pick(rng, edges, lo, hi):
    return rng.choice(edges) if rng.random() < 0.3 else short(rng.uniform(lo, hi))


def driving_inputs(rng):
    return {
        'curr_x': short(rng.uniform(-200, 200)), 'curr_y': short(rng.uniform(-200, 200)),
        'speed': pick(rng, [0.0, 4.5, 9.0, 9.75, 10.5, 15.0], -1.0, 16.0),
        'collision': rng.random() < 0.2,
        'min_pos': pick(rng, [0.0, 0.5, 4.0], 0.0, 5.0),
        'action_list': [pick(rng, [0.0, -0.8, 0.8], -0.8, 0.8) for _ in range(4)],
        'total_step_counter': rng.randrange(0, 500000),
        'episode_step_counter': rng.randrange(0, 1000),
        'distance': pick(rng, [0.0, 6.0, 20.0], 0.0, 20.0),
    }


def humanoid_observation(rng):
    obs = [short(rng.gauss(0, 1)) for _ in range(25)]
    obs[0] = pick(rng, [0.5, 0.8, 1.0, 1.5, 2.0, 2.1], 0.3, 2.4)
    obs[22] = pick(rng, [0.0, -1.0, 5.67], -3.0, 8.0)
    return obs


def door_observation(rng):
    obs = [short(rng.uniform(-1, 1)) for _ in range(39)]
    obs[28] = pick(rng, [0.0, 0.2, 1.0, 1.35, 1.57], -0.1, 1.6)
    obs[38] = 1.0 if obs[28] > 1.0 else -1.0
    return obs


def number(x):
    x = float(x)
    if math.isnan(x):
        return 'nan'
    if math.isinf(x):
        return 'inf' if x > 0 else '-inf'
    return x


def case(inputs, result):
    total, components = result
    return {'inputs': inputs, 'total': number(total),
            'components': {k: number(v) for k, v in components.items()}}


def main():
    rng = random.Random(20261213)
    n = 200
    data = {}
    driving = [driving_inputs(rng) for _ in range(n)]
    data['box13_revolve_driving'] = [case(d, box13(d['curr_x'], d['curr_y'], d['speed'], d['collision'],
                                                   d['min_pos'], d['action_list'])) for d in driving]
    args14 = ('curr_x', 'curr_y', 'speed', 'collision', 'action_list', 'total_step_counter',
              'episode_step_counter', 'min_pos', 'distance')
    data['box14_revolve_auto_driving'] = [case(d, box14(*[d[a] for a in args14])) for d in driving]
    data['box12_mutation_of_box14'] = [case(d, box12(*[d[a] for a in args14])) for d in driving]
    data['expert_driving'] = [case(d, expert_driving(d['speed'], d['min_pos'], d['distance'],
                                                     d['action_list'])) for d in driving]
    humanoid = [humanoid_observation(rng) for _ in range(n)]
    data['box15_revolve_humanoid'] = [case({'observation': o}, box15(np.array(o))) for o in humanoid]
    data['box16_revolve_auto_humanoid'] = [case({'observation': o}, box16(np.array(o))) for o in humanoid]
    expert_h = []
    for o in humanoid:
        action = [short(rng.uniform(-0.4, 0.4)) for _ in range(17)]
        xv = short(rng.uniform(-2, 6))
        expert_h.append(case({'x_velocity': xv, 'torso_z': o[0], 'action': action},
                             expert_humanoid(xv, o[0], action)))
    data['expert_humanoid'] = expert_h
    door = [door_observation(rng) for _ in range(n)]
    vel = [[short(rng.gauss(0, 3)) for _ in range(30)] for _ in range(n)]
    data['box17_revolve_door'] = [case({'observation': o, 'joint_velocities': v},
                                       box17(np.array(o), np.array(v), np.zeros(28)))
                                  for o, v in zip(door, vel)]
    data['box18_revolve_auto_door'] = [case({'observation': o}, box18(np.array(o))) for o in door]
    data['expert_door'] = [case({'observation': o, 'joint_velocities': v},
                                expert_door(o[35:38], o[28], v)) for o, v in zip(door, vel)]
    out = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'data', 'paper_rewards.json')
    with open(out, 'w') as f:
        json.dump({'generator': 'tests/python/paper_rewards.py', 'numpy': np.__version__,
                   'rewards': data}, f, separators=(',', ':'))
    print(f'wrote {sum(len(v) for v in data.values())} cases to {os.path.normpath(out)}', file=sys.stderr)


if __name__ == '__main__':
    main()
