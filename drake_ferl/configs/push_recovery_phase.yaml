# Issue 18's phase-observation lever on the push-recovery walker: the shipped push-recovery
# walker (analysis/policies/ferl_push_recovery_v1, Table II's 20 observations) trained on with the
# gait phase's sin and cos added to its observation (env.include_phase), so that it can tell
# a push at lift-off from one at touchdown. The warm start gives the two new inputs zero
# weights (train.grow_observations), so the walker starts out as the source. The push
# curriculum continues from the source's last ceiling (125 N) to 200 N; the rest as
# configs/push_recovery.yaml (w = 0.2, 5 s episodes, one push per cycle, target_kl 0.02).
init_from: analysis/policies/ferl_push_recovery_v1
scenario:
  control: {weight: 0.2}
env:
  task: walk
  episode_seconds: 5.0
  include_phase: true
  perturbation: {enabled: true, force_min: 10.0, force_max: 200.0}
ppo: {target_kl: 0.02}
push_curriculum: {enabled: true, start_force_max: 125.0, step: 25.0, promote_at: 0.5}
timesteps: 800000
