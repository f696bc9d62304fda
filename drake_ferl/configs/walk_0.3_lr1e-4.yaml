# Issue 18's walker at 0.3 m/s: walk_0.3_lr3e-5.yaml with a larger learning rate, 1e-4. At
# 3e-5 the walker stayed stable (KL 0.011-0.024 per update) but at its reference's pace
# (0.14 m/s) for 614 k env steps; this asks whether larger policy steps find a faster stride.
# Everything else as walk_0.3_lr3e-5.yaml (FERL w = 0.2 on configs/gait_brisk.yaml, std 0.018,
# target_kl 0.02, the `straight` reward).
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
ppo: {log_std_init: -4.0, learning_rate: 1.0e-4, target_kl: 0.02}
timesteps: 1000000
