# ../base.yaml with a 73.5 mm step (67.5 there), 0.294 m/s nominal: the longest step that passes the
# whole pass with the roll lift (feasibility --capture-step ../capture_step_roll_lift.yaml; 74 mm fails the knee rate).
period: 0.5
step_length: 0.0735
step_height: 0.012
stance_width: 0.01398
stance_height: 0.205
stance_x: 0.00689
sway_amplitude: 0.018
double_support_ratio: 0.0
sway_phase: 0.3062
ramp_time: 0.5
trunk_plan: zmp
zmp_corrections: 2
zmp_cycle: exact
swing_ramp: 0.15
swing_space: joint
