# Issue 18's push-recovery walker: FERL w = 0.2 on the default gait (the feasible one), warm
# started from the shipped flat-ground walker analysis/policies/ferl_w0.2 (its scenario is the
# default one, so its weights fit), trained on with pushes under the issue's first lever,
# a push curriculum. One push per gait cycle (the paper's schedule), of 10 N up to a ceiling
# that starts at 50 N and rises by 25 N after every update in which half of the training
# episodes last the whole 25 s, up to 200 N (above the 175 N forward target; the paper's
# 300 N is past the robot's bound).
# Episodes of 5 s (the Monte Carlo's horizon), not 25 s: with a push in each of the 36 cycles
# of a 25 s episode, only 2-14 % of the training episodes lasted the whole 25 s at the
# curriculum's first 10-50 N (warm start, exploration noise on), so the ceiling never rose
# in 123 k steps; 5 s holds about 7 pushes, and the living reward is the same per step.
# The capture-step reference (control.capture_step) is not used: alone it did not help
# (analysis/pushes/capture_step/).
# Table III's walking reward, Table I's PPO; target_kl 0.02 as the pushed walker of
# ferl_walk_push.yaml, so that the warm start is not unlearned in the first updates.
init_from: analysis/policies/ferl_w0.2
scenario:
  control: {weight: 0.2}
env:
  task: walk
  episode_seconds: 5.0
  perturbation: {enabled: true, force_min: 10.0, force_max: 200.0}
ppo: {target_kl: 0.02}
push_curriculum: {enabled: true, start_force_max: 50.0, step: 25.0, promote_at: 0.5}
timesteps: 600000
