# III-D with three levers that the paper's Table I and Table III leave open:
# - a riser curriculum: training steps start 2 mm high and grow by 1 mm after every PPO update
#   in which 30 % of the finished training episodes reached the top, up to the task's 15 mm
#   (StairsConfig.rise), on which the run is evaluated. The reference gait alone reaches the
#   top of 2 mm steps in 5 of 5 episodes, of 3 mm ones in 4 of 5, of 5 mm ones in 2 of 5, and
#   climbs 2.0 of the 10 mm and 0.2 of the 15 mm ones (python -m drake_ferl.evaluate
#   --reference-only --task stairs --rise R --episodes 5). Tried first: starting at 5 mm, 200 k env steps never got
#   past 9 % of the training episodes to the top; at 2 mm with promotion at 50 %, 184 k steps
#   stayed between 22 % and 47 % (the exploration noise trips the robot), so never promoted;
# - a small initial exploration noise, ppo.log_std_init -3 (std 0.05), as the default walker
#   of configs/ferl_walk.yaml uses: with Table I's std 0.37 the stairs trainings' episodes
#   lasted 0.7 s at first and 1.4 s after 1 M paper steps, too short to reach any top.
# - a fall charged at most 100 steps of the living cost (env.fall_charge_cap, about
#   1 / (1 - gamma)), not the whole rest of the episode: with the whole charge (up to -2400)
#   a fall dwarfed all else: with the first two levers alone (promotion at 30 %) the run
#   reached 3 mm steps after one update, then slid from 25 % to 10-14 % of its episodes
#   reaching the top over 100 k steps while it learned not to fall.
# The tries' learning curves: analysis/sweep/stairs_curriculum_tries/.
# Otherwise the stairs entries' settings (configs/stairs.yaml: normalised rewards).
# Why at all: after 4 M paper steps on the 15 mm steps from the start, the FERL policy had
# learned to stand on the first step rather than to climb (analysis/REPORT.md, III-D).
ppo:
  normalize_rewards: true
  log_std_init: -3.0
env:
  task: stairs
  fall_charge_cap: 100
stairs_curriculum: {enabled: true, start_rise: 0.002, step: 0.001, promote_at: 0.3}
