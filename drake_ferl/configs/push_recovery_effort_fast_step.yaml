# Issue 18: the shipped push-recovery walker (analysis/policies/ferl_push_recovery) trained on
# with a reference that steps much sooner when pushed: the capture step's clock may run up to
# 2.5 times real time (max_speedup 1.5, timing_gain 4 per m/s) instead of 1.5 times. The ideal
# one-step recovery of the bound (analysis/pushes/bounds/) lands its step about 0.1 s after the
# push, while the gait's next touchdown can be 0.3 s away, over which the capture point grows
# e^(omega t) ~ 9-fold. Played as trained, the shipped walker does not use the faster clock
# (validation seed 2100, 60 forward/backward trials: 40 survive at the trained 2 / 0.5, 41 at
# 4 / 1.5, 35 at 8 / 2.0); the question is whether training on it does. The rest as
# push_recovery_effort_grace.yaml (saturation charged only 0.4 s after each push).
base: push_recovery_effort_grace.yaml
init_from: analysis/policies/ferl_push_recovery
scenario:
  control:
    capture_step: {timing_gain: 4.0, max_speedup: 1.5}
timesteps: 400000
