# Issue 18's push-recovery walker, trained on at low, time-correlated exploration noise.
# The shipped walker (analysis/policies/ferl_push_recovery_v1, push_recovery.yaml) trained at
# its source's learned std of about 0.37, under which only 26-29 % of its 5 s training
# episodes lasted; the stairs walker (issue 19) learned at std 0.018 and a small learning
# rate. Here: a warm start from it with the std reset (init_reset_std) to 0.03, noise
# correlated over 0.05 s (ppo.noise_correlation_time), learning rate 3e-5, target_kl 0.05;
# the paper's schedule (one push per cycle) of 10 N up to a ceiling that starts at 100 N
# (where the shipped walker is) and rises by 25 N after each update in which half of the
# 10 s training episodes last, up to 200 N. Table III's walking reward.
init_from: analysis/policies/ferl_push_recovery_v1
init_reset_std: true
scenario:
  control: {weight: 0.2}
env:
  task: walk
  episode_seconds: 10.0
  perturbation: {enabled: true, force_min: 10.0, force_max: 200.0}
ppo: {log_std_init: -3.5, noise_correlation_time: 0.05, learning_rate: 3.0e-5, target_kl: 0.05}
push_curriculum: {enabled: true, start_force_max: 100.0, step: 25.0, promote_at: 0.5}
timesteps: 1000000
