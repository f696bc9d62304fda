# III-D with a riser curriculum: the stairs entries' settings (configs/stairs.yaml: Table I's
# PPO with normalised rewards) and training steps that start 5 mm high and grow by 2.5 mm
# after every PPO update in which half of the finished training episodes reached the top,
# up to the task's 15 mm (StairsConfig.rise), on which the run is evaluated.
# Why: the reference gait alone reaches the top of 5 mm steps in 1 of 3 episodes but climbs
# 0.3 of the 15 mm ones, and after 4 M paper steps on the 15 mm steps the FERL policy had
# learned to stand on the first step rather than to climb (analysis/REPORT.md, III-D).
ppo:
  normalize_rewards: true
env:
  task: stairs
stairs_curriculum: {enabled: true, start_rise: 0.005, step: 0.0025, promote_at: 0.5}
