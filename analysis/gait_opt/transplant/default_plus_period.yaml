# The hand-set default gait with only period taken from analysis/gait_opt/sweep/gait_v0.125.yaml
period: 1.1213
step_length: 0.070081
