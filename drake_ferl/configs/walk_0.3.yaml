# Issue 18's walker at the paper's 0.3 m/s: FERL w = 0.2 on the brisk gait
# (configs/gait_brisk.yaml, nominal 0.178 m/s, the fastest screened gait that passes every
# feasibility check and walks alone), under the `straight` variant of Table III's reward, as
# the main job (ferl_walk.yaml), with its std 0.05 exploration; Table I's PPO otherwise.
# The brisk gait falls within 3-8 s under std 0.05 action noise, as every fast screened gait
# does (analysis/gait_walk_0.3/README.md), so the training episodes start short; a smaller
# std made the first PPO update throw the walker over (try 2 there).
scenario:
  control: {weight: 0.2}
  gait:  # configs/gait_brisk.yaml, every field written out
    period: 0.607
    step_length: 0.054
    step_height: 0.01526
    stance_width: 0.01019
    stance_height: 0.2016
    stance_x: 0.01423
    sway_amplitude: 0.018
    double_support_ratio: 0.2034
    sway_phase: 0.3062
    ramp_time: 0.607
env: {task: walk, reward: straight}
ppo: {log_std_init: -3.0}
timesteps: 1000000
