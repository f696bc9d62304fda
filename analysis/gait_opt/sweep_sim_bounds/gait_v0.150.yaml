# Optimised by: python -m drake_ferl.optimize_gait --speeds 0.05 0.075 0.1 0.125 0.15 0.175 0.2 --bound sway_amplitude 0 0.025 --bound period 0.5 0.8 --out-dir analysis/gait_opt/sweep_sim_bounds
# nominal speed 0.1500 m/s; feasible by python -m drake_ferl.feasibility (400 samples per cycle)
# margins: balance 6.26 mm, torque 0.869 N m, joint rates 0.32 rad/s, reach 15.5 mm, joint limits 0.444 rad, normal force 6.90 N
period: 0.7731
step_length: 0.057982
step_height: 0.01509
stance_width: 0.01224
stance_height: 0.20502
stance_x: 0.0141
sway_amplitude: 0.02497
double_support_ratio: 0.2764
sway_phase: 0.4369
ramp_time: 0.8
