# Issue 18: the shipped push walker trained on with a gait clock that runs backward after a
# backward push (control.capture_step.reverse_gain, a variant): a backward trunk velocity error
# beyond the deadband slows the clock to 1 - 6 (-e_x - 0.1 m/s), down to -1, so the stance leg
# sweeps forward under a trunk that moves back and the swing foot steps back. Played without
# retraining, it lifts the shipped walker's survival of hard backward pushes (110-175 N, seed
# 2300) from 28 % to 44 % (analysis/pushes/reverse_clock/). The rest as
# push_recovery_effort_grace.yaml, which trained the shipped walker.
base: push_recovery_effort_grace.yaml
init_from: analysis/policies/ferl_push_recovery
scenario:
  control:
    capture_step: {reverse_gain: 6.0, max_reverse: 2.0}
timesteps: 400000
