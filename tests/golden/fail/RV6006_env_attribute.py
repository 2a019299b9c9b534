# `revolvec import`: a quantity read from the environment object.
# task: humanoid
# expect: RV6006 at 5
def compute_reward(env, x_velocity):
    height = env.data.qpos[2]
    return x_velocity + height, {"forward": x_velocity, "height": height}
