# The servo-effort walker of push_recovery_effort_cost10_100N.yaml (655,360 steps at pushes of
# 10-100 N, servos saturated 0.35 % of the time walking alone, analysis/pushes/recovery_effort/)
# trained on with the push ceiling rising again, slowly: by 10 N after each update in which
# 85 % of the 5 s training episodes lasted (that run held 86-94 % at 100 N). With the
# curriculum's 25 N at 50 %, the ceiling rose to 150 N within 61 k steps and the saturation
# with it (push_recovery_effort_cost10.yaml). The rest as push_recovery_effort_cost10_100N.yaml.
init_from: analysis/pushes/recovery_effort/cost10_100N/best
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
push_curriculum: {enabled: true, start_force_max: 100.0, step: 10.0, promote_at: 0.85}
timesteps: 1000000
