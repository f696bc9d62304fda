# Optimised by: python -m drake_ferl.optimize_gait --max-speed --speed-range 0.18 0.34 --base runs/issue18/opt_zmp_cruise01/base.yaml --free period step_height stance_width stance_height stance_x double_support_ratio --screen 128 --starts 3 --walk-seconds 0 --json runs/issue18/opt_zmp_cruise01/result.json --out runs/issue18/opt_zmp_cruise01/best.yaml
# nominal speed 0.1925 m/s; feasible by python -m drake_ferl.feasibility (400 samples per cycle)
# margins: balance 2.80 mm, torque 0.512 N m, joint rates 0.35 rad/s, reach 34.6 mm, joint limits 0.275 rad, normal force 6.16 N
period: 0.7308
step_length: 0.070339
step_height: 0.032
stance_width: 0.02992
stance_height: 0.18556
stance_x: 0.00147
sway_amplitude: 0.018
double_support_ratio: 0.1063
sway_phase: 0.3062
ramp_time: 0.607
trunk_plan: zmp
swing_ramp: 0.1
