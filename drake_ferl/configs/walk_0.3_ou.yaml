# Issue 18's walker at 0.3 m/s with exploration noise correlated in time
# (ppo.noise_correlation_time 0.05 s, std 0.03). At std 0.018 and target_kl 0.02
# (walk_0.3_lr3e-5.yaml, walk_0.3_lr1e-4.yaml) every update stopped at its first minibatch
# and moved the mean by a few thousandths of the action span: stable, but no faster than the
# reference (0.14 m/s). White noise of std 0.05 trips the brisk gait (3 of 4 episodes fall);
# correlated noise of std 0.03 and 0.05 s walks it 4 of 4 x 25 s
# (python scripts/walk_under_noise.py drake_ferl/configs/gait_brisk.yaml 0.03
# --correlation-time 0.05), with a larger std, so a larger step per update under the same KL.
# FERL w = 0.2 on configs/gait_brisk.yaml, the `straight` reward, learning rate 3e-5.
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
ppo: {log_std_init: -3.5, noise_correlation_time: 0.05, learning_rate: 3.0e-5, target_kl: 0.05}
timesteps: 1000000
