# The stairs reference (issue 19): a gait that lifts the swing ankle 26 mm, the 15 mm riser plus
# 11 mm (the default gait lifts 16 mm), and passes every check of the feasibility pass.
# Found in two steps (analysis/gait_stairs/README.md):
# 1. python -m drake_ferl.gait_screen --out DIR --draws 1500 --box period 0.7 1.1
#      --box speed 0.05 0.12 --box step_height 0.025 0.032
#    56 draws passed the nominal checks at 160 samples; one (draw 32) walked 10 s alone from
#    3 seeds, with 0.16 mm of balance margin (and -0.5 mm at 400 samples);
# 2. python -m drake_ferl.optimize_gait --speed 0.0985 --base (draw 32) --free sway_amplitude
#      sway_phase stance_x --bound sway_amplitude 0.019 0.023 --bound sway_phase 0.33 0.43
#      --bound stance_x 0.016 0.022 --walk-seconds 25 --walk-seeds 3
#    moved those three within small boxes to a balance margin of 2.2 mm; it walks 25 s alone
#    from 3 of 3 seeds.
period: 0.968123
step_length: 0.04768
step_height: 0.0261462
stance_width: 0.0100956
stance_height: 0.196311
stance_x: 0.016
sway_amplitude: 0.023
double_support_ratio: 0.337789
sway_phase: 0.43
ramp_time: 0.968123
