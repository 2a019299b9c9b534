"""Reference values for the paper's reward functions, computed by the printed
Python itself (appendix G, boxes 13-18, read from the transcriptions in
tests/data/python_rewards/paper/, and box 12, the mutation of box 14),
plus the expert rewards of appendix C written from their equations.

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

# ----------------------------------------------------------------- boxes 13-18

# The printed functions, typed in once: the import test's transcriptions
# (tests/data/python_rewards/paper/, each file's header says what was
# repaired), loaded here as they are.
PAPER = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'data', 'python_rewards', 'paper')


def printed(file):
    path = os.path.join(PAPER, file)
    namespace = {}
    with open(path, encoding='utf-8') as f:
        exec(compile(f.read(), path, 'exec'), namespace)
    return namespace['compute_reward']


box13 = printed('box13_driving_revolve.py')
box14 = printed('box14_driving_revolve_auto.py')
box15 = printed('box15_humanoid_revolve.py')
box16 = printed('box16_humanoid_revolve_auto.py')
box17 = printed('box17_door_revolve.py')
box18 = printed('box18_door_revolve_auto.py')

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
