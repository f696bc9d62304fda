# Optimised by: python -m drake_ferl.optimize_gait --max-speed --speed-range 0.18 0.34 --base runs/issue18/opt_zmp_cruise/base.yaml --free period step_height stance_width stance_height stance_x double_support_ratio --screen 128 --starts 3 --walk-seconds 0 --json runs/issue18/opt_zmp_cruise/result.json --out runs/issue18/opt_zmp_cruise/best.yaml
# nominal speed 0.1975 m/s; feasible by python -m drake_ferl.feasibility (400 samples per cycle)
# margins: balance 3.18 mm, torque 0.676 N m, joint rates 0.69 rad/s, reach 25.3 mm, joint limits 0.419 rad, normal force 6.57 N
period: 0.7119
step_length: 0.0703
step_height: 0.01501
stance_width: 0.01003
stance_height: 0.19407
stance_x: 0.00661
sway_amplitude: 0.018
double_support_ratio: 0.1
sway_phase: 0.3062
ramp_time: 0.607
trunk_plan: zmp
swing_ramp: 0.2
