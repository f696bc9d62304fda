# Issue 18: the shipped push walker fine-tuned as a left-right symmetric policy
# (ppo.symmetric_policy, a variant). Played in the mirror world, the shipped walker survives
# hard backward pushes (110-175 N, seed 2300) in the opposite quarter of its stride to where it
# survives them as it is (analysis/pushes/symmetry/): each leg learned a recovery the other did
# not. The symmetric policy averages the walker with its mirror image, so a recovery learned by
# one leg is the other's too. The rest as push_recovery_effort_grace.yaml, which trained it.
base: push_recovery_effort_grace.yaml
init_from: analysis/policies/ferl_push_recovery
ppo: {symmetric_policy: true}
timesteps: 400000
