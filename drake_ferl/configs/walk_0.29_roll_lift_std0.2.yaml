# The next rung of the noise ladder: the std 0.15 walker
# (analysis/gait_walk_0.3/exact_cycle/step_length/ferl_step72.5_std0.15, 0.271 m/s on the test
# seeds against 0.259 for ferl_walk_fast_feasible, 0.263 at std 0.1) trained on at std 0.2
# (log_std_init -1.6). Each doubling of the noise so far bought 1.5-3 % of stride.
base: walk_0.29_roll_lift_std0.1.yaml
init_from: analysis/gait_walk_0.3/exact_cycle/step_length/ferl_step72.5_std0.15
ppo: {log_std_init: -1.6}
timesteps: 409600
