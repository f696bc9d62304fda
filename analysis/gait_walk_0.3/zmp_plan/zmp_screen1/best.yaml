# python -m drake_ferl.gait_screen --out runs/issue18/zmp_screen1 --draws 1000 --seed 11 --trunk-plan zmp --box speed 0.16 0.30 --box period 0.45 0.8 --walk-seconds 3 --walk-seeds 1
# screen draw #473: nominal 0.1666 m/s
period: 0.5022
step_length: 0.04184
step_height: 0.01446
stance_width: 0.01103
stance_height: 0.1991
stance_x: 0.01711
sway_amplitude: 0.016
double_support_ratio: 0.1565
sway_phase: 0.2481
ramp_time: 0.5022
trunk_plan: zmp
