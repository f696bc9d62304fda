# Optimised by: python -m drake_ferl.optimize_gait --max-speed --speed-range 0.18 0.34 --base analysis/gait_walk_0.3/joint_swing/base.yaml --free period step_height stance_width stance_height stance_x double_support_ratio --screen 128 --starts 3 --walk-seconds 0 --json analysis/gait_walk_0.3/joint_swing/result.json --out analysis/gait_walk_0.3/joint_swing/best.yaml
# nominal speed 0.2100 m/s; feasible by python -m drake_ferl.feasibility (400 samples per cycle)
# margins: balance 0.35 mm, torque 0.726 N m, joint rates 0.08 rad/s, reach 21.4 mm, joint limits 0.496 rad, normal force 6.42 N
period: 0.5489
step_length: 0.057635
step_height: 0.015
stance_width: 0.01025
stance_height: 0.20571
stance_x: 0.00053
sway_amplitude: 0.018
double_support_ratio: 0.1
sway_phase: 0.3062
ramp_time: 0.607
trunk_plan: zmp
swing_ramp: null
swing_space: joint
