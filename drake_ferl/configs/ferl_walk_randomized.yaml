# The main job's walker (ferl_walk.yaml) trained with domain randomisation, for the Drake
# beside MuJoCo comparison (issue 17): every episode draws its ground friction, trunk mass and
# centre of mass, servo gains and one control step of action latency (env.randomization,
# drake_ferl/randomization.py; the ranges are RandomizationConfig's defaults).
# Otherwise identical to ferl_walk.yaml: the paper's walking task with w = 0.2 on the faster
# reference gait (gait_fast.yaml), PPO with Table I's settings.
# Two named levers differ from the bare defaults, each measured in the README:
# - env.reward: straight, Table III plus a heading and a lateral-velocity term;
# - ppo.log_std_init: -3.0, a small initial exploration noise (std 0.05).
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
env:
  task: walk
  reward: straight
  randomization: {enabled: true}
ppo: {log_std_init: -3.0}
timesteps: 1000000
