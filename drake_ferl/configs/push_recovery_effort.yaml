# Issue 18's push-recovery walker, trained on with a cost on saturated servos: the step-timing
# walker's 491,520 checkpoint (analysis/pushes/recovery_timing/run_1.2M/policy_491k, trained
# by push_recovery_timing.yaml), whose forward/backward survival (81 %) came with its servos
# saturated 10 % of the time, and whose later checkpoints bought more with 28-43 %
# (analysis/pushes/recovery_timing/run_1.2M/saturation_by_checkpoint.png). The reward is
# Table III's walking reward plus the servo_effort variant's `saturation` term (a cost for a
# control step in which any servo reached 99 % of its torque limit), so that the walker
# keeps learning to recover while staying a FERL gait (< 5 % saturated, gait_quality).
# Exploration as push_recovery_lownoise.yaml (std reset to 0.03, correlated over 0.05 s,
# target_kl 0.05; learning rate 1e-4): at the source's std of 0.35 the noise alone saturates
# a servo in 89 % of the control steps (11 % without noise, 16 % at std 0.03; the 491 k
# walker, 4 episodes of 5 s), so the cost would charge the noise and not the policy.
# The rest as push_recovery_timing.yaml, the curriculum from the 100 N it had reached.
init_from: analysis/pushes/recovery_timing/run_1.2M/policy_491k
init_reset_std: true
scenario:
  control:
    weight: 0.2
    capture_step: {enabled: true, timing_gain: 2.0, max_speedup: 0.5}
env:
  task: walk
  reward: servo_effort
  # 4 per saturated step: at 1 (the default) the deterministic walker's saturation rose from
  # 4.6-6.4 % to 9-14 % (gait_quality, seeds 2000, 2001) within 120 k steps, the ceiling at 150 N
  saturation_cost: 4.0
  episode_seconds: 5.0
  perturbation: {enabled: true, force_min: 10.0, force_max: 200.0}
ppo: {log_std_init: -3.5, noise_correlation_time: 0.05, learning_rate: 1.0e-4, target_kl: 0.05}
push_curriculum: {enabled: true, start_force_max: 100.0, step: 25.0, promote_at: 0.5}
timesteps: 800000
