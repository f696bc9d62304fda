# Optimised by: python -m drake_ferl.optimize_gait --speeds 0.05 0.075 0.1 0.125 0.15 0.175 0.2 0.225 0.25 0.3 --out-dir analysis/gait_opt/sweep
# nominal speed 0.1250 m/s; feasible by python -m drake_ferl.feasibility (400 samples per cycle)
# margins: balance 6.42 mm, torque 0.858 N m, joint rates 0.38 rad/s, reach 15.6 mm, joint limits 0.355 rad, normal force 6.84 N
period: 1.1213
step_length: 0.070081
step_height: 0.02824
stance_width: 0.01
stance_height: 0.1968
stance_x: 0.02058
sway_amplitude: 0.03542
double_support_ratio: 0.2504
sway_phase: 0.3915
ramp_time: 0.8
