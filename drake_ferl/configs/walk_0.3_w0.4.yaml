# Issue 18's walker at the paper's 0.3 m/s with a larger w (a variant): FERL on the brisk gait
# (configs/gait_brisk.yaml, nominal 0.178 m/s, the fastest screened gait that passes every
# feasibility check and walks alone) with w = 0.4 instead of the paper's 0.2, so that the
# policy's corrections can lengthen the stride by twice as much (the reference's cadence is
# fixed, so a faster walk must come from a longer stride). The gait phase is observed
# (env.include_phase) so that a correction can follow the stride. The exploration noise in
# joint space is the main job's (std 0.025 x w 0.4 = 0.05 x 0.2 = 0.01 rad). At w = 0.2 the
# trainings of walk_0.3*.yaml stayed at the brisk gait's own pace (0.136-0.150 m/s).
scenario:
  control: {weight: 0.4}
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
env: {task: walk, reward: straight, include_phase: true}
ppo: {log_std_init: -3.69, learning_rate: 1.0e-4, target_kl: 0.05}
timesteps: 1500000
