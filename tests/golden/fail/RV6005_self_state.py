# `revolvec import`: state kept on `self` between calls.
# task: driving
# expect: RV6005 at 6
def compute_reward(self, speed):
    acceleration = speed - self.last_speed
    self.last_speed = speed
    return -abs(acceleration), {"comfort": -abs(acceleration)}
