# Section III-D, stairs: FERL (w = 0.2) and plain RL on the stairs task (Table III's stairs
# reward; terrain: StairsConfig's 5 steps of 15 mm rise and 0.14 m run from x = 0.25 m) with
# the default walking gait as the reference, for the paper's budget of 4 M paper steps. The
# paper's w = 0.2 climbed after 1 M steps; its plain RL had failed after 3 M. Evaluation
# reports the fraction of episodes that reach the top (the trunk half a run over the landing).
#   python -m drake_ferl.sweep --grid drake_ferl/configs/sweep_stairs.yaml --out runs/sweep_stairs
entries:
  - {name: reference-stairs, weight: 0.0, train: false, task: stairs}
  - {name: ferl-w0.2-stairs, weight: 0.2, task: stairs, seeds: [0]}
  - {name: plain-stairs, reference: false, task: stairs, seeds: [0]}
evaluate_pushes: false
