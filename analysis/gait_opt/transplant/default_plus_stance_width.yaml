# The hand-set default gait with only stance_width taken from analysis/gait_opt/sweep/gait_v0.125.yaml
stance_width: 0.01
