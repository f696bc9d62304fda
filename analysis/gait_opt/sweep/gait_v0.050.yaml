# Optimised by: python -m drake_ferl.optimize_gait --speeds 0.05 0.075 0.1 0.125 0.15 0.175 0.2 0.225 0.25 0.3 --out-dir analysis/gait_opt/sweep
# nominal speed 0.0500 m/s; feasible by python -m drake_ferl.feasibility (400 samples per cycle)
# margins: balance 17.33 mm, torque 0.999 N m, joint rates 2.37 rad/s, reach 9.8 mm, joint limits 0.359 rad, normal force 6.80 N
period: 2.0
step_length: 0.05
step_height: 0.015
stance_width: 0.01
stance_height: 0.20518
stance_x: 0.02201
sway_amplitude: 0.03899
double_support_ratio: 0.5505
sway_phase: 0.8675
ramp_time: 0.8
