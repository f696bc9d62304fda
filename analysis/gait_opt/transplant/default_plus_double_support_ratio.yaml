# The hand-set default gait with only double_support_ratio taken from analysis/gait_opt/sweep/gait_v0.125.yaml
double_support_ratio: 0.2504
