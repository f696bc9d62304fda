# walk_0.29_roll_lift_std0.1.yaml at three times the main job's action noise (std 0.15,
# log_std_init -1.9) and twice as long: std 0.1 lengthened the stride of
# analysis/policies/ferl_walk_fast_feasible_v1 by 1-2 % in 327,680 env steps
# (analysis/gait_walk_0.3/exact_cycle/step_length/ferl_step72.5_std0.1/). Is noise the lever?
base: walk_0.29_roll_lift_std0.1.yaml
ppo: {log_std_init: -1.9}
timesteps: 655360
