# A slow reference gait that passes every check of `python -m drake_ferl.feasibility`
# (found by hand, not optimised): a 1.6 s cycle (nominal 0.0625 m/s) keeps the swing knee under
# the servo's 7.48 rad/s, a 20 mm lift lowers the swing rates further, and a sway phase lag of
# pi/4 puts the sway's peak in the middle of each single support instead of at its start, so
# the ZMP stays on the stance sole. Not yet played in the simulator.
period: 1.6
step_height: 0.02
sway_amplitude: 0.035
sway_phase: 0.785398
# Fields not set above keep the hand-set gait's values (the GaitConfig defaults before
# session 3, drake_ferl/configs/gait_hand.yaml), written out so this file means what it did.
step_length: 0.05
stance_width: 0.0177
stance_height: 0.215
stance_x: 0.0
double_support_ratio: 0.5
ramp_time: 0.8
