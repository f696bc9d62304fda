# python -m drake_ferl.gait_screen --out analysis/gait_default/screen
# screen draw #348: nominal 0.1487 m/s
period: 0.6031
step_length: 0.04483
step_height: 0.0129
stance_width: 0.01247
stance_height: 0.2076
stance_x: 0.008804
sway_amplitude: 0.01791
double_support_ratio: 0.2278
sway_phase: 0.3907
ramp_time: 0.6031
