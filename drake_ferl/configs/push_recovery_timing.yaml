# Issue 18's push-recovery walker on a reference that steps sooner when pushed: the shipped
# walker (analysis/policies/ferl_push_recovery_v1, push_recovery.yaml) trained on with the
# capture-step reference's step timing (control.capture_step: footholds moved by the capture
# point, the gait's clock sped up by 2 per m/s of velocity error beyond 0.1 m/s, at most
# 1.5 times real time). Alone that reference survives the III-C forward/backward pushes no
# better than the paper's (analysis/pushes/capture_step/README.md); the question is whether
# the policy can use it. The rest as push_recovery.yaml, the curriculum from 100 N.
init_from: analysis/policies/ferl_push_recovery_v1
scenario:
  control:
    weight: 0.2
    capture_step: {enabled: true, timing_gain: 2.0, max_speedup: 0.5}
env:
  task: walk
  episode_seconds: 5.0
  perturbation: {enabled: true, force_min: 10.0, force_max: 200.0}
ppo: {target_kl: 0.02}
push_curriculum: {enabled: true, start_force_max: 100.0, step: 25.0, promote_at: 0.5}
timesteps: 1200000
