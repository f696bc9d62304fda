# Issue 18: the shipped push-recovery walker (analysis/policies/ferl_push_recovery, the grace
# run's 163,840-step checkpoint) trained on with both ways of charging saturation away from
# pushes at once: a 0.4 s grace after each push (push_recovery_effort_grace.yaml) and a quarter
# of the episodes with no push, charged throughout (perturbation.calm_fraction,
# push_recovery_effort_calm.yaml). Alone, the grace run learned to saturate walking alone after
# 369 k steps, and the calm run's recovery wore away; the calm share here is half the calm
# run's so that three episodes in four still meet pushes. The learning rate is a third of the
# grace run's (1e-4), since the source is already the best FERL gait of either run.
base: push_recovery_effort_cost10_100N.yaml
init_from: analysis/policies/ferl_push_recovery
env:
  saturation_grace: 0.4
  perturbation: {force_max: 175.0, calm_fraction: 0.25}
ppo: {learning_rate: 3.0e-5}
timesteps: 600000
