# Optimised by: python -m drake_ferl.optimize_gait --speeds 0.05 0.075 0.1 0.125 0.15 0.175 0.2 --bound sway_amplitude 0 0.025 --bound period 0.5 0.8 --out-dir analysis/gait_opt/sweep_sim_bounds
# nominal speed 0.0500 m/s; feasible by python -m drake_ferl.feasibility (400 samples per cycle)
# margins: balance 11.65 mm, torque 0.951 N m, joint rates 1.25 rad/s, reach 22.6 mm, joint limits 0.462 rad, normal force 6.91 N
period: 0.7694
step_length: 0.019235
step_height: 0.01691
stance_width: 0.01
stance_height: 0.20831
stance_x: -0.00349
sway_amplitude: 0.01999
double_support_ratio: 0.4465
sway_phase: 0.7012
ramp_time: 0.8
