# Issue 18's push-recovery walker trained where the III-C Monte Carlo finds it failing: the
# step-timing reference of push_recovery_timing.yaml, with the pushes of the test's range
# (10-175 N) from the start, fore-aft and sideways only (a vertical push tests nothing) and in
# every other gait cycle, so that a 5 s episode survives often enough to learn from.
# The push curriculum stayed at 100 N in every earlier run (its promotion asks half of the
# episodes whole under a push every cycle), so the policy never trained on the 100-175 N
# pushes where its failures are. Evaluation still plays the paper's schedule.
init_from: analysis/policies/ferl_push_recovery_v1
scenario:
  control:
    weight: 0.2
    capture_step: {enabled: true, timing_gain: 2.0, max_speedup: 0.5}
env:
  task: walk
  episode_seconds: 5.0
  perturbation: {enabled: true, force_min: 10.0, force_max: 175.0, axes: xy, every_cycles: 2}
ppo: {target_kl: 0.02}
timesteps: 1200000
