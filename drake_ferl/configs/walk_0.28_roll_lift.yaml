# walk_0.3_exact_roll_lift.yaml on a longer step: 70 mm a step instead of 67.5, 0.28 m/s
# nominal. With the roll lift it passes the whole feasibility pass, 5 of 5 x 25 s
# (analysis/gait_walk_0.3/exact_cycle/step_length/); 72.5 mm (0.29 m/s, walk_0.29_roll_lift.yaml)
# passes its 3 x 10 s walking check, but stays up 25 s in 2 of 10.
# Meant to be warm-started from analysis/policies/ferl_walk_roll_lift (--init-from).
base: walk_0.3_exact_roll_lift.yaml
scenario:
  gait: {step_length: 0.070}
timesteps: 409600
