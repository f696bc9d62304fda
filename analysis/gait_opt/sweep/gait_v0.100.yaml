# Optimised by: python -m drake_ferl.optimize_gait --speeds 0.05 0.075 0.1 0.125 0.15 0.175 0.2 0.225 0.25 0.3 --out-dir analysis/gait_opt/sweep
# nominal speed 0.1000 m/s; feasible by python -m drake_ferl.feasibility (400 samples per cycle)
# margins: balance 8.86 mm, torque 0.874 N m, joint rates 0.14 rad/s, reach 4.9 mm, joint limits 0.338 rad, normal force 6.71 N
period: 1.5132
step_length: 0.07566
step_height: 0.03202
stance_width: 0.01
stance_height: 0.20265
stance_x: 0.02543
sway_amplitude: 0.04227
double_support_ratio: 0.2877
sway_phase: 0.4627
ramp_time: 0.8
