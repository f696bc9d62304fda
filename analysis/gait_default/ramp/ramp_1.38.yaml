# The default gait (GaitConfig) with ramp_time 1.38 s instead of one cycle (0.69 s)
period: 0.69
step_length: 0.047
step_height: 0.016
stance_width: 0.0102
stance_height: 0.205
stance_x: 0.0055
sway_amplitude: 0.015
double_support_ratio: 0.31
sway_phase: 0.45
ramp_time: 1.38
