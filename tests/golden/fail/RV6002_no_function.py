# `revolvec import`: a file with constants but no reward function.
# task: driving
# expect: RV6002 at 4
SPEED_TEMP = 0.5
