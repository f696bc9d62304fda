# Issue 18's walker at the paper's 0.3 m/s, walk_0.3.yaml with the learning-rate lever that
# the stairs runs found (issue 19): at Table I's 3e-4 the first PPO update of walk_0.3.yaml
# moved the policy by an approximate KL of 9.5 (clipped fraction 0.93), and with std 0.018
# it threw the walker over; here std 0.018 (log_std_init -4), learning rate 3e-5 and
# target_kl 0.02. Everything else as walk_0.3.yaml (FERL w = 0.2 on configs/gait_brisk.yaml,
# the `straight` reward).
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
ppo: {log_std_init: -4.0, learning_rate: 3.0e-5, target_kl: 0.02}
timesteps: 1000000
