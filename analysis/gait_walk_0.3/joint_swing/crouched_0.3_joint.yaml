# crouched_0.3_cartesian.yaml with the joint-space swing.
period: 0.523
step_length: 0.07845
step_height: 0.01502
stance_width: 0.01398
stance_height: 0.175
stance_x: 0.00689
sway_amplitude: 0.018
double_support_ratio: 0.1003
sway_phase: 0.3062
ramp_time: 0.607
trunk_plan: zmp
swing_space: joint
swing_ramp: null
