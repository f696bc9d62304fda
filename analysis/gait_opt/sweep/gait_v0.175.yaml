# Optimised by: python -m drake_ferl.optimize_gait --speeds 0.05 0.075 0.1 0.125 0.15 0.175 0.2 0.225 0.25 0.3 --out-dir analysis/gait_opt/sweep
# nominal speed 0.1750 m/s; feasible by python -m drake_ferl.feasibility (400 samples per cycle)
# margins: balance 2.30 mm, torque 0.832 N m, joint rates 0.27 rad/s, reach 17.5 mm, joint limits 0.455 rad, normal force 6.92 N
period: 0.6985
step_length: 0.061119
step_height: 0.015
stance_width: 0.01374
stance_height: 0.20263
stance_x: 0.01389
sway_amplitude: 0.02407
double_support_ratio: 0.2206
sway_phase: 0.338
ramp_time: 0.8
