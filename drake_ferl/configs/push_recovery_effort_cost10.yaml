# push_recovery_effort.yaml with a saturation cost of 10 instead of 4 per saturated step.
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
  perturbation: {enabled: true, force_min: 10.0, force_max: 200.0}
ppo: {log_std_init: -3.5, noise_correlation_time: 0.05, learning_rate: 1.0e-4, target_kl: 0.05}
push_curriculum: {enabled: true, start_force_max: 100.0, step: 25.0, promote_at: 0.5}
timesteps: 800000
