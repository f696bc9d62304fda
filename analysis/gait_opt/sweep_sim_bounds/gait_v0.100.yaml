# Optimised by: python -m drake_ferl.optimize_gait --speeds 0.05 0.075 0.1 0.125 0.15 0.175 0.2 --bound sway_amplitude 0 0.025 --bound period 0.5 0.8 --out-dir analysis/gait_opt/sweep_sim_bounds
# nominal speed 0.1000 m/s; feasible by python -m drake_ferl.feasibility (400 samples per cycle)
# margins: balance 9.66 mm, torque 0.915 N m, joint rates 1.85 rad/s, reach 25.6 mm, joint limits 0.445 rad, normal force 6.96 N
period: 0.7606
step_length: 0.03803
step_height: 0.015
stance_width: 0.01003
stance_height: 0.20078
stance_x: 0.01071
sway_amplitude: 0.02189
double_support_ratio: 0.3374
sway_phase: 0.5227
ramp_time: 0.8
