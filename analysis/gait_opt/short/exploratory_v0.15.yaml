# Exploratory, not reproducible by one documented command: an earlier run of the optimiser at
# 0.15 m/s (seed 1, 8 starts, 512 screened points, warm-started from a 0.125 m/s optimum, before
# the stance_x and sway bounds were widened). Feasible by every check (balance 6.2 mm).
period: 0.6304
step_length: 0.04728
step_height: 0.015
stance_width: 0.01
stance_height: 0.20675
stance_x: 0.00997
sway_amplitude: 0.01752
double_support_ratio: 0.2758
sway_phase: 0.4276
# Fields not set above keep the hand-set gait's values (the GaitConfig defaults before
# session 3, drake_ferl/configs/gait_hand.yaml), written out so this file means what it did.
ramp_time: 0.8
