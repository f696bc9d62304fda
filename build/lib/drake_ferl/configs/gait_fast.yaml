# A faster reference gait: 0.6 s cycles of 0.08 m steps, nominal 0.267 m/s. Alone (w = 0) it
# walks 25 s on flat ground in 10 of 10 seeds at 0.272 m/s, drifting 0.79 m sideways on average
# (python -m drake_ferl.evaluate --reference-only --gait drake_ferl/configs/gait_fast.yaml).
# The shorter cycle needs less sway: 0.01 m (0.015 m in the 0.8 s hand-set gait, gait_hand.yaml).
period: 0.6
step_length: 0.08
sway_amplitude: 0.01
# Fields not set above keep the hand-set gait's values (the GaitConfig defaults before
# session 3, drake_ferl/configs/gait_hand.yaml), written out so this file means what it did.
step_height: 0.03
stance_width: 0.0177
stance_height: 0.215
stance_x: 0.0
double_support_ratio: 0.5
sway_phase: 0.0
ramp_time: 0.8
