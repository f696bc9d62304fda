# Optimised by: python -m drake_ferl.optimize_gait --max-speed --speed-range 0.26 0.36 --base analysis/gait_walk_0.3/exact_cycle/base.yaml --free period step_height stance_width stance_height stance_x double_support_ratio --bound period 0.4 0.8 --bound step_height 0.01 0.03 --bound double_support_ratio 0 0.3 --screen 128 --starts 3 --walk-seconds 0 --json runs/exact_screen/maxspeed.json --out runs/exact_screen/maxspeed.yaml
# nominal speed 0.3069 m/s; feasible by python -m drake_ferl.feasibility (400 samples per cycle)
# margins: balance 4.28 mm, torque 0.273 N m, joint rates 0.11 rad/s, reach 23.8 mm, joint limits 0.520 rad, normal force 7.16 N
period: 0.4994
step_length: 0.076627
step_height: 0.01059
stance_width: 0.01516
stance_height: 0.20043
stance_x: 0.00028
sway_amplitude: 0.018
double_support_ratio: 0.0
sway_phase: 0.3062
ramp_time: 0.5
trunk_plan: zmp
zmp_corrections: 2
zmp_cycle: exact
swing_ramp: 0.15
swing_space: joint
