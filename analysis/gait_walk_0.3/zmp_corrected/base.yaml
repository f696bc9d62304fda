# The joint-swing search base (../joint_swing/base.yaml) with its ZMP plan corrected twice by the
# whole-body ZMP (gait.zmp_corrections, drake_ferl/zmp_plan.py).
period: 0.523
step_length: 0.052954
step_height: 0.01502
stance_width: 0.01398
stance_height: 0.20704
stance_x: 0.00689
sway_amplitude: 0.018
double_support_ratio: 0.1003
sway_phase: 0.3062
ramp_time: 0.607
trunk_plan: zmp
swing_ramp: null
swing_space: joint
zmp_corrections: 2
