# drake_ferl/configs/ferl_walk.yaml with one lever changed, for a same-seed, same-budget
# comparison with the default walker's run (409,600 env steps = 1.64 M paper steps).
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
env: {task: walk, reward: paper}
ppo: {log_std_init: -3.0}
timesteps: 409600
