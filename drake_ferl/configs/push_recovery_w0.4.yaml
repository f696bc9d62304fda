# Issue 18's "larger w" lever on the push-recovery walker: the shipped push-recovery walker
# (analysis/policies/ferl_push_recovery_v1, w = 0.2) trained on at w = 0.4, twice the policy's
# authority over its reference, so that it can step further than the reference's own timing
# allows (175 N forward is past the one-step bound). The warm start rescales the action head
# so the corrections w * a start out as the source's (train.keep_commands).
# The push curriculum continues from the source's last ceiling (125 N) to 200 N; the rest
# as configs/push_recovery.yaml (5 s episodes, one push per cycle, target_kl 0.02).
init_from: analysis/policies/ferl_push_recovery_v1
scenario:
  control: {weight: 0.4}
env:
  task: walk
  episode_seconds: 5.0
  perturbation: {enabled: true, force_min: 10.0, force_max: 200.0}
ppo: {target_kl: 0.02}
push_curriculum: {enabled: true, start_force_max: 125.0, step: 25.0, promote_at: 0.5}
timesteps: 800000
