# The hand-set default gait with only step_height taken from analysis/gait_opt/sweep/gait_v0.125.yaml
step_height: 0.02824
