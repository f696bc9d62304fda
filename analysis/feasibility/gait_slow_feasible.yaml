# A slow reference gait that passes every check of `python -m drake_ferl.feasibility`
# (found by hand, not optimised): a 1.6 s cycle (nominal 0.0625 m/s) keeps the swing knee under
# the servo's 7.48 rad/s, a 20 mm lift lowers the swing rates further, and a sway phase lag of
# pi/4 puts the sway's peak in the middle of each single support instead of at its start, so
# the ZMP stays on the stance sole. Not yet played in the simulator.
period: 1.6
step_height: 0.02
sway_amplitude: 0.035
sway_phase: 0.785398
