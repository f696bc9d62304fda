# Optimised by: python -m drake_ferl.optimize_gait --speeds 0.05 0.075 0.1 0.125 0.15 0.175 0.2 --bound sway_amplitude 0 0.025 --bound period 0.5 0.8 --out-dir analysis/gait_opt/sweep_sim_bounds
# nominal speed 0.1250 m/s; feasible by python -m drake_ferl.feasibility (400 samples per cycle)
# margins: balance 10.08 mm, torque 0.914 N m, joint rates 0.11 rad/s, reach 12.9 mm, joint limits 0.449 rad, normal force 6.92 N
period: 0.8
step_length: 0.05
step_height: 0.015
stance_width: 0.01
stance_height: 0.21063
stance_x: 0.01187
sway_amplitude: 0.02271
double_support_ratio: 0.3432
sway_phase: 0.5409
ramp_time: 0.8
