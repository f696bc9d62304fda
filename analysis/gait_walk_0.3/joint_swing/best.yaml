# Optimised by: python -m drake_ferl.optimize_gait --max-speed --speed-range 0.18 0.34 --base analysis/gait_walk_0.3/joint_swing/base.yaml --free period step_height stance_width stance_height stance_x double_support_ratio --screen 128 --starts 3 --walk-seconds 0 --json analysis/gait_walk_0.3/joint_swing/result.json --out analysis/gait_walk_0.3/joint_swing/best.yaml
# nominal speed 0.2100 m/s; feasible by python -m drake_ferl.feasibility (400 samples per cycle)
# margins: balance 0.99 mm, torque 0.740 N m, joint rates 0.07 rad/s, reach 21.6 mm, joint limits 0.502 rad, normal force 6.21 N
period: 0.5697
step_length: 0.059819
step_height: 0.01501
stance_width: 0.01383
stance_height: 0.20497
stance_x: 0.00055
sway_amplitude: 0.018
double_support_ratio: 0.1
sway_phase: 0.3062
ramp_time: 0.607
trunk_plan: zmp
swing_ramp: null
swing_space: joint
