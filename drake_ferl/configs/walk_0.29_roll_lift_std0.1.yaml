# walk_0.29_roll_lift.yaml warm-started from analysis/policies/ferl_walk_fast_feasible_v1 with
# twice the action noise (std 0.1, init_reset_std): does a policy that explores more find a
# longer stride? Every walker so far kept its reference's early speed
# (analysis/gait_walk_0.3/exact_cycle/step_length/).
base: walk_0.29_roll_lift.yaml
init_from: analysis/policies/ferl_walk_fast_feasible_v1
init_reset_std: true
ppo: {log_std_init: -2.3}
timesteps: 327680
