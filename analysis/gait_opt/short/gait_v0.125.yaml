# Optimised by: python -m drake_ferl.optimize_gait --speed 0.125 --bound period 0.5 0.7 --bound sway_amplitude 0 0.02 --out analysis/gait_opt/short/gait_v0.125.yaml --json analysis/gait_opt/short/gait_v0.125.json
# nominal speed 0.1250 m/s; feasible by python -m drake_ferl.feasibility (400 samples per cycle)
# margins: balance 7.17 mm, torque 0.924 N m, joint rates 0.10 rad/s, reach 17.2 mm, joint limits 0.484 rad, normal force 6.78 N
period: 0.6919
step_length: 0.043244
step_height: 0.015
stance_width: 0.01405
stance_height: 0.20974
stance_x: 0.00612
sway_amplitude: 0.02
double_support_ratio: 0.3656
sway_phase: 0.5671
ramp_time: 0.8
