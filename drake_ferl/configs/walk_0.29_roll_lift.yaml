# walk_0.3_exact_roll_lift.yaml on a 72.5 mm step (67.5 there), 0.29 m/s nominal: the
# longest step of base.yaml's gait that passes the feasibility pass with the roll lift (the
# walking check's 3 of 3 x 10 s; 2 of 10 stay up 25 s alone). Its early speed is 0.26 m/s
# (analysis/gait_walk_0.3/exact_cycle/step_length/). Meant to be warm-started from
# analysis/policies/ferl_walk_roll_lift (--init-from).
base: walk_0.3_exact_roll_lift.yaml
scenario:
  gait: {step_length: 0.0725}
timesteps: 614400
