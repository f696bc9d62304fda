# Issue 18's step-timing lever pushed further: push_recovery_timing.yaml with the gait's clock
# sped up twice as hard (4 per m/s of velocity error beyond 0.1 m/s) and up to twice real time
# (max_speedup 1.0), to measure whether the walker uses a reference that steps sooner still.
# Everything else as push_recovery_timing.yaml.
init_from: analysis/policies/ferl_push_recovery
scenario:
  control:
    weight: 0.2
    capture_step: {enabled: true, timing_gain: 4.0, max_speedup: 1.0}
env:
  task: walk
  episode_seconds: 5.0
  perturbation: {enabled: true, force_min: 10.0, force_max: 200.0}
ppo: {target_kl: 0.02}
push_curriculum: {enabled: true, start_force_max: 100.0, step: 25.0, promote_at: 0.5}
timesteps: 1200000
