# The hand-set default gait with only sway_phase taken from analysis/gait_opt/sweep/gait_v0.125.yaml
sway_phase: 0.3915
