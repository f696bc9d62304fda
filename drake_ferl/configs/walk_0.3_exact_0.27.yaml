# Issue 18's walker at the paper's 0.3 m/s: FERL w = 0.2 under the `straight` reward, as
# walk_0.3.yaml, on the 0.27 m/s nominal reference analysis/gait_walk_0.3/exact_cycle/base.yaml
# (the ZMP plan's exact periodic cycle, a variant; every nominal check of the feasibility pass
# passes). Played alone it falls after 1.8-2.3 s, walking ahead of its plan (up to 0.43 m/s,
# analysis/gait_walk_0.3/exact_cycle/trace_alone.txt),
# so a policy that keeps it up may walk faster than its nominal speed. The 0.294 m/s draw of
# walk_0.3_exact.yaml fell within 0.65 s in training, too soon to learn from.
base: walk_0.3.yaml
scenario:
  gait:  # analysis/gait_walk_0.3/exact_cycle/base.yaml, every field written out
    period: 0.5
    step_length: 0.0675
    step_height: 0.012
    stance_width: 0.01398
    stance_height: 0.205
    stance_x: 0.00689
    sway_amplitude: 0.018
    double_support_ratio: 0.0
    sway_phase: 0.3062
    ramp_time: 0.5
    trunk_plan: zmp
    zmp_corrections: 2
    zmp_cycle: exact
    swing_ramp: 0.15
    swing_space: joint
timesteps: 600000
