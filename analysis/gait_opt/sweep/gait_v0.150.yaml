# Optimised by: python -m drake_ferl.optimize_gait --speeds 0.05 0.075 0.1 0.125 0.15 0.175 0.2 0.225 0.25 0.3 --out-dir analysis/gait_opt/sweep
# nominal speed 0.1500 m/s; feasible by python -m drake_ferl.feasibility (400 samples per cycle)
# margins: balance 3.75 mm, torque 0.823 N m, joint rates 1.38 rad/s, reach 17.0 mm, joint limits 0.382 rad, normal force 6.89 N
period: 0.9348
step_length: 0.07011
step_height: 0.01684
stance_width: 0.01
stance_height: 0.19684
stance_x: 0.0199
sway_amplitude: 0.0325
double_support_ratio: 0.1876
sway_phase: 0.2855
ramp_time: 0.8
