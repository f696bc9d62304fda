# Issue 18's walker at the paper's 0.3 m/s: FERL w = 0.2 under the `straight` reward on the
# 0.27 m/s nominal exact-cycle reference (walk_0.3_exact_0.27.yaml) with capture-point
# feedback (control.capture_step, a variant) whose zero error is the plan's trunk velocity
# (nominal_velocity: plan). The reference alone falls after 1.8-2.3 s; with this feedback it
# passes the feasibility pass's walking check 5 of 5 x 25 s, walking 4.58 m on average
# (analysis/gait_walk_0.3/exact_cycle/), so the training episodes start long and the policy
# is left to add speed.
base: walk_0.3_exact_0.27.yaml
scenario:
  control:
    capture_step: {enabled: true, gain: 0.5, nominal_velocity: plan}
