# Section III-C, robustness: FERL (w = 0.2) and plain RL trained with the paper's pushes on
# from the start (once per gait cycle, 10-300 N for one 5 ms step along a random world axis),
# the paper's budget of 4 M paper steps, Table I's PPO and Table III's reward on the default
# gait. Each run is evaluated with and without pushes.
#   python -m drake_ferl.sweep --grid drake_ferl/configs/sweep_push.yaml --out runs/sweep_push
entries:
  - {name: reference, weight: 0.0, train: false}
  - {name: ferl-w0.2-push, weight: 0.2, perturb: true, seeds: [0]}
  - {name: plain-push, reference: false, perturb: true, seeds: [0]}
