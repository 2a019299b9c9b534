# REvolve style on the loop task: integer step counters with // and %, a
# curriculum weight, a ternary and int/float mixing.
# task: loop
# expect: ok
import numpy as np


def compute_reward(speed, collision, min_pos, total_step_counter, episode_step_counter):
    phase = total_step_counter // 10000
    curriculum = min(1.0, 0.25 * (phase + 1))
    lap_bonus = 1.0 if episode_step_counter % 100 == 0 and episode_step_counter > 0 else 0.0
    speed_term = curriculum * np.exp(-abs(speed - 9.75) / 1.75)
    centre_term = (1 - curriculum) * np.exp(-min_pos)
    crash = -1.0 * collision
    total = speed_term + centre_term + lap_bonus + crash
    return total, {"speed_term": speed_term, "centre_term": centre_term, "lap_bonus": lap_bonus, "crash": crash}
