# push_recovery_effort_cost10_100N.yaml with saturation charged only where the robot walks
# undisturbed: half of the episodes have no push (perturbation.calm_fraction) and are charged
# throughout; in the other half, a step is free from the first push on (saturation_grace
# covers the 5 s episode), at the issue's 10-175 N. A grace of 0.4 s after each push
# (push_recovery_effort_grace.yaml) let the walker saturate 13-41 % of the time walking alone
# from 369 k steps on: with a push every 0.69 s, nearly every state is close to a free one.
base: push_recovery_effort_cost10_100N.yaml
env:
  saturation_grace: 5.0
  perturbation: {force_max: 175.0, calm_fraction: 0.5}
