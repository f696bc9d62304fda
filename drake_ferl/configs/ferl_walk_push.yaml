# The pushed walker (the paper's section III-C): the main job's walker (ferl_walk.yaml, shipped
# in analysis/policies/ferl_walk_w0.2) trained on with the paper's pushes on: once per gait
# cycle, 10-300 N for one 5 ms step along a random world axis.
# The scenario must be the source walker's: the weights were learned for that reference gait.
init_from: analysis/policies/ferl_walk_w0.2
scenario:
  control: {weight: 0.2}
  gait: {period: 0.6, step_length: 0.08, sway_amplitude: 0.01}
env: {task: walk, reward: straight, perturbation: {enabled: true}}
ppo: {log_std_init: -3.0, target_kl: 0.02}
timesteps: 600000
