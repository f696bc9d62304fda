# push_recovery_effort_cost10.yaml with the pushes held at 10-100 N (no curriculum): at cost 4 and
# 10 with the curriculum, the ceiling rose to 150 N within 61 k steps and the deterministic
# walker's saturation rose with it (4.6 % to 9 % on seed 2000 by 164 k steps); here the question
# is whether the cost lowers it when the pushes do not grow.
base: push_recovery_effort_cost10.yaml
env: {perturbation: {force_max: 100.0}}
push_curriculum: {enabled: false}  # (its start_force_max, the base's 100 N, is then unused)
