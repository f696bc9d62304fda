# The hand-set reference gait: the GaitConfig defaults up to session 2 (0.8 s cycles of 0.05 m
# steps, nominal 0.125 m/s). It walks alone (10 of 10 episodes of 25 s,
# `python -m drake_ferl.evaluate --reference-only --gait drake_ferl/configs/gait_hand.yaml
# --episodes 10`: 2.68 m, 0.107 m/s), but it fails the feasibility pass: the swing knee needs
# 14.6 rad/s against the servo's 7.48, and late in each single support the ZMP is 23.5 mm
# inside of the stance sole (a "falling" step). Kept for comparisons with the default.
period: 0.8
step_length: 0.05
step_height: 0.03
stance_width: 0.0177
stance_height: 0.215
stance_x: 0.0
sway_amplitude: 0.015
double_support_ratio: 0.5
sway_phase: 0.0
ramp_time: 0.8
