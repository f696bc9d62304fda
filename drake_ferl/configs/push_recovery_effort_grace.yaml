# push_recovery_effort_cost10_100N.yaml with saturation free for 0.4 s from each push's start
# (env.saturation_grace) and the pushes held at the issue's 10-175 N: every run that charged
# saturation during recoveries gave up backward recovery (50-54 %); the FERL criterion is
# measured walking alone, so here only the unpushed steps (about 40 % of a 0.69 s cycle) pay.
base: push_recovery_effort_cost10_100N.yaml
env: {saturation_grace: 0.4, perturbation: {force_max: 175.0}}
