# configs/gait_brisk.yaml with the ZMP trunk plan (issue 18)
period: 0.607
step_length: 0.054
step_height: 0.01526
stance_width: 0.01019
stance_height: 0.2016
stance_x: 0.01423
sway_amplitude: 0.018
double_support_ratio: 0.2034
sway_phase: 0.3062
ramp_time: 0.607
trunk_plan: zmp
