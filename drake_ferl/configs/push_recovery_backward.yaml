# Issue 18's push-recovery walker trained on with a longer backward capture step: the
# step-timing walker's 491,520 checkpoint (analysis/pushes/recovery_timing/run_1.2M/policy_491k)
# survives forward pushes to 145 N but backward ones fail from 102 N, just past the ankle
# bound; its reference shifts a foothold back by at most 20 mm against a 47 mm stride.
# Played without retraining, a 40 or 60 mm backward bound made it worse (80 -> 78 / 70 %,
# analysis/pushes/capture_backward/); here the policy trains with 50 mm. The rest as
# push_recovery_timing.yaml, the curriculum from the 100 N the source had reached.
init_from: analysis/pushes/recovery_timing/run_1.2M/policy_491k
scenario:
  control:
    weight: 0.2
    capture_step: {enabled: true, timing_gain: 2.0, max_speedup: 0.5, max_backward: 0.05}
env:
  task: walk
  episode_seconds: 5.0
  perturbation: {enabled: true, force_min: 10.0, force_max: 200.0}
ppo: {target_kl: 0.02}
push_curriculum: {enabled: true, start_force_max: 100.0, step: 25.0, promote_at: 0.5}
timesteps: 600000
