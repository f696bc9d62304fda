# The hand-set default gait with only stance_x taken from analysis/gait_opt/sweep/gait_v0.125.yaml
stance_x: 0.02058
