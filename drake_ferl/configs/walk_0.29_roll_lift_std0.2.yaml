# The next rung of the noise ladder: the std 0.15 walker (shipped as
# analysis/policies/ferl_walk_fast_feasible since 2026-12-24: 0.271 m/s on the test seeds,
# against 0.259 for ferl_walk_fast_feasible_v1 and 0.263 at std 0.1) trained on at std 0.2
# (log_std_init -1.6). Each step up the noise so far bought 1.5-3 % of stride.
base: walk_0.29_roll_lift_std0.1.yaml
init_from: analysis/policies/ferl_walk_fast_feasible
ppo: {log_std_init: -1.6}
timesteps: 409600
