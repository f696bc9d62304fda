# Optimised by: python -m drake_ferl.optimize_gait --max-speed --speed-range 0.18 0.34 --base runs/issue18/opt_zmp_cubic/base.yaml --free period step_height stance_width stance_height stance_x double_support_ratio --screen 128 --starts 3 --walk-seconds 0 --json runs/issue18/opt_zmp_cubic/result.json --out runs/issue18/opt_zmp_cubic/best.yaml
# nominal speed 0.2025 m/s; feasible by python -m drake_ferl.feasibility (400 samples per cycle)
# margins: balance 6.47 mm, torque 0.744 N m, joint rates 0.10 rad/s, reach 19.0 mm, joint limits 0.515 rad, normal force 6.38 N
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
