# III-D, issue 19, the learning-rate lever: stairs_soft_gamma999.yaml
# (std 0.05, gamma 0.999, the fall charged
# for every step it cuts off, on the 1.1 s stairs reference with the soft landing) with
# learning rate 3.0e-5 instead of Table I's 3e-4. At 3e-4 the very first update moved the policy
# far: approximate KL 2.4 (std 0.05) and 0.36 (std 0.018, past its target_kl of 0.02 at the
# first minibatch), clipped fractions 0.9 and 0.41, and the training episodes reaching the
# top fell from 23 % to 9 % and from 62 % to 17 % within four updates. Adam moves every
# weight by about the learning rate per step whatever the gradient's size, so the smaller
# the exploration std, the larger each step is against it; the stairs reference is precise
# enough that such a step in a random direction breaks the climb.
# Budget: the issue's limit, 1 M env steps (4 M paper steps).
scenario:
  control:
    weight: 0.2
    stairs_plan:  # configs/stairs_soft_plan.yaml, every field written out
      enabled: true
      speed_ratio: 0.894
      x_offset: 0.0
      footholds: true
      edge_margin: 0.015
      per_tread: 3
      rise_fraction: 0.4
      edge_lift: 0.01
      flight_crouch: 0.01
      transfer: 0.75
      trunk_spline: true
      trunk_share: 0.3
      soft_landing: true
  gait:  # configs/stairs_reference_gait.yaml, every field written out
    period: 1.1
    step_length: 0.04768
    step_height: 0.0261462
    stance_width: 0.0100956
    stance_height: 0.196311
    stance_x: 0.016
    sway_amplitude: 0.023
    double_support_ratio: 0.40
    sway_phase: 0.43
    ramp_time: 1.1
ppo:
  learning_rate: 3.0e-5
  normalize_rewards: true
  log_std_init: -3.0
  gamma: 0.999
env:
  task: stairs
timesteps: 1000000
