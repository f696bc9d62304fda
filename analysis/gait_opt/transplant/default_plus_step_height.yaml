# The hand-set default gait with only step_height taken from analysis/gait_opt/sweep/gait_v0.125.yaml
step_height: 0.02824
# Fields not set above keep the hand-set gait's values (the GaitConfig defaults before
# session 3, drake_ferl/configs/gait_hand.yaml), written out so this file means what it did.
period: 0.8
step_length: 0.05
stance_width: 0.0177
stance_height: 0.215
stance_x: 0.0
sway_amplitude: 0.015
double_support_ratio: 0.5
sway_phase: 0.0
ramp_time: 0.8
