# The shipped ferl_walk_fast_feasible (72.5 mm step, std 0.15, 0.271 m/s) on a 73.5 mm step
# (0.294 m/s nominal): the longest step of this gait that passes the whole feasibility pass
# (the 74 mm step misses the knee's 7.48 rad/s by 0.01;
# analysis/gait_walk_0.3/exact_cycle/step_length/step73.5.yaml), at the same noise.
base: walk_0.29_roll_lift_std0.15.yaml
init_from: analysis/policies/ferl_walk_fast_feasible
scenario:
  gait: {step_length: 0.0735}
timesteps: 409600
