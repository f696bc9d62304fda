# Issue 18: the shipped push-recovery walker (analysis/policies/ferl_push_recovery) trained on
# the schedule target's own pushes: 25 s episodes of one push per cycle, 10-100 N along any
# axis, as push_ceiling plays them. It survives 14 of those 20 test episodes, falling after
# 4-19 s (seeds 1000-1019), while the 5 s training episodes of every earlier run never reach
# the drifted, turned states that a walker meets after a dozen pushes. Its six falls there
# came after sideways pushes of 76-96 N (3), backward ones of 89-97 N (2) and a forward one of
# 74 N (evaluate's last_push_before_fall). The rest as push_recovery_effort_grace.yaml
# (saturation charged only away from pushes), at the grace+calm fine-tune's learning rate.
base: push_recovery_effort_grace.yaml
init_from: analysis/policies/ferl_push_recovery
env:
  episode_seconds: 25.0
  perturbation: {force_max: 100.0}
ppo: {learning_rate: 3.0e-5}
timesteps: 400000
