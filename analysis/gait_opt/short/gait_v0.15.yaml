# Optimised by: python -m drake_ferl.optimize_gait --speed 0.15 --bound period 0.5 0.7 --bound sway_amplitude 0 0.02 --out analysis/gait_opt/short/gait_v0.15.yaml --json analysis/gait_opt/short/gait_v0.15.json
# nominal speed 0.1500 m/s; feasible by python -m drake_ferl.feasibility (400 samples per cycle)
# margins: balance 4.81 mm, torque 0.892 N m, joint rates 0.27 rad/s, reach 13.4 mm, joint limits 0.467 rad, normal force 6.94 N
period: 0.6854
step_length: 0.051405
step_height: 0.015
stance_width: 0.01
stance_height: 0.21191
stance_x: 0.00926
sway_amplitude: 0.0195
double_support_ratio: 0.2439
sway_phase: 0.3733
ramp_time: 0.8
