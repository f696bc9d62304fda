# III-D's plain-RL comparison for the stairs reference run (configs/stairs_reference_direct.yaml
# on branch issue19-reference): the same task, budget and levers where they apply (the task's
# 15 mm flight from the start, normalised rewards, initial std 0.05, the fall charge capped at
# 100 steps, gamma 0.99, 500 k env steps), without a reference: q_cmd = clip(q_zero + S * a).
scenario:
  control: {reference: false}
ppo:
  normalize_rewards: true
  log_std_init: -3.0
env:
  task: stairs
  fall_charge_cap: 100
timesteps: 500000
