# III-D's plain-RL comparison for the stairs FERL runs on the soft-landing reference
# (stairs_soft_lr3e-5.yaml): the same task (the 15 mm flight from the start), budget (1 M env
# steps, 4 M paper steps) and levers where they apply (gamma 0.999, the fall charged for every
# step it cuts off, normalised rewards, initial std 0.05, learning rate 3e-5), without a
# reference: q_cmd = clip(q_zero + S * a).
scenario:
  control: {reference: false}
ppo:
  learning_rate: 3.0e-5
  normalize_rewards: true
  log_std_init: -3.0
  gamma: 0.999
env:
  task: stairs
timesteps: 1000000
