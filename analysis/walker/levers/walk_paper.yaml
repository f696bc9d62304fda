# drake_ferl/configs/ferl_walk.yaml with one lever changed, for a same-seed, same-budget
# comparison with the default walker's run (409,600 env steps = 1.64 M paper steps).
scenario:
  control: {weight: 0.2}
  gait: {period: 0.6, step_length: 0.08, sway_amplitude: 0.01}
env: {task: walk, reward: paper}
ppo: {log_std_init: -3.0}
timesteps: 409600
