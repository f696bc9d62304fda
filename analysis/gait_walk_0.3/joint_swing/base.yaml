# The 0.2025 m/s ZMP-plan gait (../cruise_swing/max_speed/zmp_cubic/best.yaml) with the joint-space swing: the
# optimiser's base here, and grid.py's.
period: 0.523
step_length: 0.052954
step_height: 0.01502
stance_width: 0.01398
stance_height: 0.20704
stance_x: 0.00689
sway_amplitude: 0.018
double_support_ratio: 0.1003
sway_phase: 0.3062
ramp_time: 0.607
trunk_plan: zmp
swing_ramp: null
swing_space: joint
