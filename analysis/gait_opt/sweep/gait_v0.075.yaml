# Optimised by: python -m drake_ferl.optimize_gait --speeds 0.05 0.075 0.1 0.125 0.15 0.175 0.2 0.225 0.25 0.3 --out-dir analysis/gait_opt/sweep
# nominal speed 0.0750 m/s; feasible by python -m drake_ferl.feasibility (400 samples per cycle)
# margins: balance 15.61 mm, torque 0.957 N m, joint rates 0.19 rad/s, reach 3.0 mm, joint limits 0.401 rad, normal force 6.82 N
period: 1.3506
step_length: 0.050647
step_height: 0.015
stance_width: 0.01
stance_height: 0.22008
stance_x: 0.0102
sway_amplitude: 0.03414
double_support_ratio: 0.4646
sway_phase: 0.7442
ramp_time: 0.8
