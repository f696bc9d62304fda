# The joint-swing ZMP-plan gait (../joint_swing/base.yaml) with the exact periodic cycle
# (gait.zmp_cycle: exact), two multibody corrections, no double support and the cruise swing
# (ramp 0.15): the speed search's base here.
period: 0.5
step_length: 0.0675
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
