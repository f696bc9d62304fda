# Every experiment of the paper's section III in one grid, for the paper's budget of 4 M paper
# steps per run (1 M env steps of 20 ms), Table I's PPO and Table III's rewards on the default
# gait. Runs go seed-major, so each claim gets one run before any gets a second seed:
# - III-A/B, the weight sweep (the default grid of python -m drake_ferl.sweep): the reference
#   alone, FERL at w = 0.2 (3 seeds), 0.4, 0.6, 0.8, 1.0, and plain RL (3 seeds);
# - III-C, robustness: w = 0.2 and plain RL trained with the paper's pushes on from the start
#   (once per gait cycle, 10-300 N for one 5 ms step along a random world axis);
# - III-D, stairs: w = 0.2 and plain RL on the stairs task (StairsConfig: 5 steps of 15 mm
#   rise, 0.14 m run, first riser at x = 0.25 m) with the walking gait as the reference; the
#   evaluation counts the episodes that reach the top (the trunk half a run over the landing).
#   The top ends an episode, a fall pays the living reward it cuts off (EnvConfig.end_at_top,
#   charge_falls: with Table III literally both trainings learned to fall at once), and
#   configs/stairs.yaml normalises the rewards for those large fall charges. Both are trained
#   a second time with a riser curriculum and std 0.05 exploration
#   (configs/stairs_curriculum.yaml: steps 2 mm high at first, raised by 1 mm whenever 30 %
#   of the training episodes reach the top, up to 15 mm), because on the 15 mm steps from the
#   start FERL learned to stand on the first step.
# Every run is evaluated with and without pushes (on the stairs too).
#   python -m drake_ferl.sweep --grid drake_ferl/configs/sweep_paper.yaml --out runs/sweep
entries:
  - {name: reference, weight: 0.0, train: false}
  - {name: ferl-w0.2, weight: 0.2, seeds: [0, 1, 2]}
  - {name: plain, reference: false, seeds: [0, 1, 2]}
  - {name: ferl-w0.2-push, weight: 0.2, perturb: true, seeds: [0]}
  - {name: plain-push, reference: false, perturb: true, seeds: [0]}
  - {name: reference-stairs, weight: 0.0, train: false, task: stairs}
  - {name: ferl-w0.2-stairs, weight: 0.2, task: stairs, seeds: [0], config: drake_ferl/configs/stairs.yaml}
  - {name: plain-stairs, reference: false, task: stairs, seeds: [0], config: drake_ferl/configs/stairs.yaml}
  - {name: ferl-w0.4, weight: 0.4}
  - {name: ferl-w0.6, weight: 0.6}
  - {name: ferl-w0.8, weight: 0.8}
  - {name: ferl-w1.0, weight: 1.0}
  - {name: ferl-w0.2-stairs-curriculum, weight: 0.2, task: stairs, seeds: [0], config: drake_ferl/configs/stairs_curriculum.yaml}
  - {name: plain-stairs-curriculum, reference: false, task: stairs, seeds: [0], config: drake_ferl/configs/stairs_curriculum.yaml}
