# push_recovery_effort_cost10.yaml with saturation free for 0.4 s from each push's start
# (env.saturation_grace) and the pushes held at the issue's 10-175 N: every run that charged
# saturation during recoveries gave up backward recovery (50-54 %); the FERL criterion is
# measured walking alone, so here only the unpushed steps (about 40 % of a 0.69 s cycle) pay.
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
  saturation_grace: 0.4
  episode_seconds: 5.0
  perturbation: {enabled: true, force_min: 10.0, force_max: 175.0}
ppo: {log_std_init: -3.5, noise_correlation_time: 0.05, learning_rate: 1.0e-4, target_kl: 0.05}
timesteps: 800000
