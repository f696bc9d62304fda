# The stairs entries of the paper grid (sweep_paper.yaml): Table I's PPO with the rewards
# normalised (SB3 VecNormalize: divided by the running std of the discounted return). On the
# stairs a fall pays the living reward of the steps it cuts off (EnvConfig.charge_falls), about
# -2400 for an early fall, where flat-ground returns are a few hundred per second of walking;
# normalising keeps the critic's targets near 1 (PPO normalises the advantages per batch
# anyway). Not measured against the unnormalised alternative: the grid has no budget for both.
ppo:
  normalize_rewards: true
