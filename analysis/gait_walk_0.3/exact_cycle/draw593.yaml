# Screen draw 593 (python -m drake_ferl.gait_screen --out runs/exact_screen/s1 --base
# analysis/gait_walk_0.3/exact_cycle/base.yaml --draws 1500 --seed 11 --box speed 0.25 0.36 --box period
# 0.44 0.64 --box step_height 0.009 0.016 --box stance_width 0.006 0.016 --box stance_height 0.195
# 0.212 --box stance_x -0.01 0.02 --box double_support_ratio 0.0 0.08), rounded: nominal 0.2943 m/s;
# every nominal check of the feasibility pass passes at 400 samples; it falls alone.
period: 0.4885
step_length: 0.07189
step_height: 0.009937
stance_width: 0.01161
stance_height: 0.1958
stance_x: -0.002698
sway_amplitude: 0.01216
double_support_ratio: 0.009555
sway_phase: 0.6093
ramp_time: 0.4885
trunk_plan: zmp
zmp_corrections: 2
zmp_cycle: exact
swing_ramp: 0.15
swing_space: joint
