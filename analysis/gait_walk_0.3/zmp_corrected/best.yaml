# Optimised by: python -m drake_ferl.optimize_gait --max-speed --speed-range 0.18 0.34 --base analysis/gait_walk_0.3/zmp_corrected/base.yaml --free period step_height stance_width stance_height stance_x double_support_ratio --screen 128 --starts 3 --walk-seconds 0 --json analysis/gait_walk_0.3/zmp_corrected/result.json --out analysis/gait_walk_0.3/zmp_corrected/best.yaml
# nominal speed 0.2150 m/s; feasible by python -m drake_ferl.feasibility (400 samples per cycle)
# margins: balance 7.36 mm, torque 0.841 N m, joint rates 0.13 rad/s, reach 25.4 mm, joint limits 0.481 rad, normal force 6.55 N
period: 0.6292
step_length: 0.067639
step_height: 0.015
stance_width: 0.01002
stance_height: 0.19919
stance_x: 0.00054
sway_amplitude: 0.018
double_support_ratio: 0.1
sway_phase: 0.3062
ramp_time: 0.607
trunk_plan: zmp
zmp_corrections: 2
swing_ramp: null
swing_space: joint
