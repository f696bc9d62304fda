# Optimised by: python -m drake_ferl.optimize_gait --max-speed --speed-range 0.15 0.25 --speed-tol 0.005 --out analysis/gait_opt/fastest.yaml --json analysis/gait_opt/fastest.json
# nominal speed 0.1969 m/s; feasible by python -m drake_ferl.feasibility (400 samples per cycle)
# margins: balance 0.17 mm, torque 0.798 N m, joint rates 0.26 rad/s, reach 16.6 mm, joint limits 0.427 rad, normal force 6.92 N
period: 0.7221
step_length: 0.071082
step_height: 0.015
stance_width: 0.01046
stance_height: 0.19835
stance_x: 0.01927
sway_amplitude: 0.02524
double_support_ratio: 0.1414
sway_phase: 0.2178
ramp_time: 0.8
