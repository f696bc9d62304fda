# The hand-set default gait with only sway_amplitude taken from analysis/gait_opt/sweep/gait_v0.125.yaml
sway_amplitude: 0.03542
