# Issue 18: push_recovery_effort_fast_step.yaml with saturation charged three times as much
# (env.saturation_cost 30 instead of 10). There the faster capture-step clock lifted forward
# survival to 96 % (backward 67 %), but no checkpoint stayed a FERL gait: walking alone its
# servos saturated 5.4-23.5 % (analysis/pushes/recovery_effort/fast_step/). The question is
# whether a dearer saturation keeps the forward gain under the 5 % criterion.
base: push_recovery_effort_fast_step.yaml
env: {saturation_cost: 30.0}
