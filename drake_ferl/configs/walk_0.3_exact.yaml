# Issue 18's walker at the paper's 0.3 m/s: FERL w = 0.2 under the `straight` reward, as
# walk_0.3.yaml, on a 0.294 m/s nominal reference that passes every nominal check of the
# feasibility pass: the ZMP plan with the exact periodic cycle (gait.zmp_cycle: exact, a
# variant), two multibody corrections, the joint-space cruise swing and almost no double
# support (analysis/gait_walk_0.3/exact_cycle/draw593.yaml). It falls alone within ~2 s
# (pitching forward), so the policy must supply the feedback the plan lacks.
base: walk_0.3.yaml
scenario:
  gait:  # analysis/gait_walk_0.3/exact_cycle/draw593.yaml, every field written out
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
timesteps: 600000
