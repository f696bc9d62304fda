# Optimised by: python -m drake_ferl.optimize_gait --speeds 0.05 0.075 0.1 0.125 0.15 0.175 0.2 --bound sway_amplitude 0 0.025 --bound period 0.5 0.8 --out-dir analysis/gait_opt/sweep_sim_bounds
# nominal speed 0.1750 m/s; feasible by python -m drake_ferl.feasibility (400 samples per cycle)
# margins: balance 4.35 mm, torque 0.864 N m, joint rates 0.09 rad/s, reach 18.4 mm, joint limits 0.438 rad, normal force 6.90 N
period: 0.7283
step_length: 0.063726
step_height: 0.015
stance_width: 0.01008
stance_height: 0.19843
stance_x: 0.01796
sway_amplitude: 0.02276
double_support_ratio: 0.2229
sway_phase: 0.3427
ramp_time: 0.8
