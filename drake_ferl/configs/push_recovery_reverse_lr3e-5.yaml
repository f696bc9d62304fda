# push_recovery_reverse.yaml at a third of its learning rate and a tighter KL budget: trained
# at 1e-4 (target_kl 0.05) the reverse-clock fine-tune validated at 1-5 of 10 schedule episodes
# and its servos saturated 9-20 % after 123 k steps, as the earlier fine-tunes of the shipped
# walker drifted after 120-290 k steps (analysis/pushes/reverse_clock/).
base: push_recovery_reverse.yaml
ppo: {learning_rate: 3.0e-5, target_kl: 0.02}
