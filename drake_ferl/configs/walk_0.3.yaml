# Issue 18's walker at the paper's 0.3 m/s: FERL w = 0.2 on the brisk gait
# (configs/gait_brisk.yaml, nominal 0.178 m/s, the fastest screened gait that passes every
# feasibility check and walks alone), under the `straight` variant of Table III's reward, as
# the main job (ferl_walk.yaml). Table I's PPO otherwise, but with std 0.018 exploration
# (log_std_init -4): the brisk gait falls within 3-6 s under the main job's std 0.05 action
# noise (4 of 4 episodes; 25 s in 4 of 4 at std 0.02), and a first try with std 0.05 stayed
# at 5-7 s episodes for 307 k env steps (analysis/gait_walk_0.3/try1_std0.05_progress.csv);
# and target_kl 0.02: with std 0.018 alone, the first PPO update made the walker fall within
# 1-2 s (analysis/gait_walk_0.3/try2_std0.018_progress.csv).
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
ppo: {log_std_init: -4.0, target_kl: 0.02}
timesteps: 1000000
