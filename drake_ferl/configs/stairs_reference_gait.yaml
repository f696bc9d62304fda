# The stairs reference's gait (issue 19): configs/gait_stairs.yaml slowed to a 1.1 s cycle
# with 40 % of each half cycle in double support (gait_stairs: 0.968 s, 34 %), so that the
# stairs plan's weight transfer onto a long step has time (analysis/stairs_reference/README.md).
# On flat ground it passes every check of python -m drake_ferl.feasibility --gait THIS (joint
# rates, ZMP, torques, contact, walks alone) and walks 25 s alone 10 of 10 times
# (python -m drake_ferl.evaluate --reference-only --gait THIS --episodes 10 --seed 7000).
# With double support 0.45, or at gait_stairs's period, the swing knee exceeds 7.48 rad/s.
period: 1.1
step_length: 0.04768
step_height: 0.0261462
stance_width: 0.0100956
stance_height: 0.196311
stance_x: 0.016
sway_amplitude: 0.023
double_support_ratio: 0.40
sway_phase: 0.43
ramp_time: 1.1
