# III-D, issue 19's discount lever: the riser curriculum of stairs_curriculum.yaml with
# gamma = 0.995 instead of 0.99 (SB3's default; Table I gives none). At 0.99 the discounted
# return looks about 100 control steps (2 s) ahead, where the climb of the five 15 mm steps
# takes about 7 s; 0.995 looks 200 steps (4 s) ahead. The fall charge keeps its rule of
# about 1 / (1 - gamma) steps of the living cost, so it grows with gamma to 200.
# Everything else as stairs_curriculum.yaml: normalised rewards, initial std 0.05, riser
# curriculum from 2 mm by 1 mm at 30 % of an update's episodes reaching the top.
ppo:
  normalize_rewards: true
  log_std_init: -3.0
  gamma: 0.995
env:
  task: stairs
  fall_charge_cap: 200
stairs_curriculum: {enabled: true, start_rise: 0.002, step: 0.001, promote_at: 0.3}
scenario:
  control: {weight: 0.2}
timesteps: 1000000
