# Optimised by: python -m drake_ferl.optimize_gait --speeds 0.05 0.075 0.1 0.125 0.15 0.175 0.2 --bound sway_amplitude 0 0.025 --bound period 0.5 0.8 --out-dir analysis/gait_opt/sweep_sim_bounds
# nominal speed 0.0750 m/s; feasible by python -m drake_ferl.feasibility (400 samples per cycle)
# margins: balance 8.57 mm, torque 0.927 N m, joint rates 0.14 rad/s, reach 29.5 mm, joint limits 0.456 rad, normal force 6.91 N
period: 0.7477
step_length: 0.028039
step_height: 0.02219
stance_width: 0.01
stance_height: 0.20134
stance_x: 0.00019
sway_amplitude: 0.01992
double_support_ratio: 0.4163
sway_phase: 0.6875
ramp_time: 0.8
