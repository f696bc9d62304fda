# The pushed walker (the paper's section III-C): the main job's walker (ferl_walk.yaml, shipped
# in analysis/policies/ferl_walk_w0.2) trained on with the paper's pushes on: once per gait
# cycle, 10-300 N for one 5 ms step along a random world axis.
# The scenario must be the source walker's: the weights were learned for that reference gait.
# The shipped folder is slim (policy.pt, normalization.json): the warm start takes the actor,
# the critic and the observation statistics from it; Adam's moments start fresh (the run
# that made ferl_walk_push_w0.2 started from the full SB3 model, optimiser state included).
# From the walker, the paper's full 10-300 N range left training episodes at about 1 s for
# 113 k steps with no gain, so the pushes start at 10-50 N and their ceiling rises by 25 N after
# every update in which half of the training episodes last the whole 25 s (push_curriculum).
init_from: analysis/policies/ferl_walk_w0.2
scenario:
  control: {weight: 0.2}
  gait:  # the fast gait (configs/gait_fast.yaml), every field written out
    period: 0.6
    step_length: 0.08
    step_height: 0.03
    stance_width: 0.0177
    stance_height: 0.215
    stance_x: 0.0
    sway_amplitude: 0.01
    double_support_ratio: 0.5
    sway_phase: 0.0
    ramp_time: 0.8
env: {task: walk, reward: straight, perturbation: {enabled: true}}
ppo: {log_std_init: -3.0, target_kl: 0.02}
push_curriculum: {enabled: true, start_force_max: 50.0, step: 25.0, promote_at: 0.5}
timesteps: 600000
