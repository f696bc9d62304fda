# push_recovery_effort_cost10.yaml with the pushes held at 10-100 N (no curriculum): at cost 4 and
# 10 with the curriculum, the ceiling rose to 150 N within 61 k steps and the deterministic
# walker's saturation rose with it (4.6 % to 9 % on seed 2000 by 164 k steps); here the question
# is whether the cost lowers it when the pushes do not grow.
init_from: analysis/pushes/recovery_timing/run_1.2M/policy_491k
init_reset_std: true
scenario:
  control:
    weight: 0.2
    capture_step: {enabled: true, timing_gain: 2.0, max_speedup: 0.5}
env:
  task: walk
  reward: servo_effort
  saturation_cost: 10.0
  episode_seconds: 5.0
  perturbation: {enabled: true, force_min: 10.0, force_max: 100.0}
ppo: {log_std_init: -3.5, noise_correlation_time: 0.05, learning_rate: 1.0e-4, target_kl: 0.05}
timesteps: 800000
