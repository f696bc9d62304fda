# The fastest screened gait that passes every feasibility check and walks alone (issue 18's
# 0.3 m/s walker starts from it): a 0.607 s cycle of 54 mm steps, nominal 0.178 m/s.
# python -m drake_ferl.gait_screen --out DIR --draws 4000 --seed 4 --box speed 0.15 0.2
#   --box period 0.6 0.75 --box double_support_ratio 0.18 0.28 --box sway_amplitude 0.017 0.026
#   --box sway_phase 0.3 0.8
# draw 2579 of 4000 (100 passed the nominal checks, 29 walked 10 s alone from 3 seeds); it walks
# 5/5 x 25 s alone, 3.44 m on average. At 400 samples per cycle every check passes, the closest
# being the swing knee's rate (7.42 of 7.48 rad/s) and the balance (ZMP 2.4 mm inside the sole):
# python -m drake_ferl.feasibility --gait drake_ferl/configs/gait_brisk.yaml
# (analysis/gait_walk_0.3/README.md).
period: 0.607
step_length: 0.054
step_height: 0.01526
stance_width: 0.01019
stance_height: 0.2016
stance_x: 0.01423
sway_amplitude: 0.018
double_support_ratio: 0.2034
sway_phase: 0.3062
ramp_time: 0.607
