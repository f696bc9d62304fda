# The hand-set default gait with only stance_height taken from analysis/gait_opt/sweep/gait_v0.125.yaml
stance_height: 0.1968
