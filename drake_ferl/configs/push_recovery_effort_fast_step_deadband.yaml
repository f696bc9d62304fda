# Issue 18: push_recovery_effort_fast_step.yaml with the capture-step clock's deadband at
# 0.15 m/s instead of 0.1. Played walking undisturbed (seeds 2000-2002, 10 s), the shipped
# walker on the fast clock (timing_gain 4, max_speedup 1.5) with the 0.1 m/s deadband steps
# at 3.94-4.06 swings/s against the gait's 2.9, and its servos saturate 10.7-13.6 % of the
# samples: the velocity error's noise, times gain 4, races the clock. At 0.15 m/s it steps at
# 3.13 swings/s and saturates 0.23-0.41 % (analysis/pushes/recovery_effort/fast_step/
# clock_saturation.txt), which pointed at the clock for the fast-step run's saturation
# (5.4-23.5 %). Trained with this deadband it still saturated 6.3-18 % walking alone
# (analysis/pushes/recovery_effort/README.md): the clock was not the only cause.
base: push_recovery_effort_fast_step.yaml
scenario:
  control:
    capture_step: {timing_deadband: 0.15}
