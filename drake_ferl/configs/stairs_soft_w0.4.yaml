# III-D, issue 19, the w lever (a variant: the paper's is 0.2), measured on the run that climbs:
# stairs_soft_lownoise_lr1e-5.yaml (ferl_stairs' config) with w = 0.4, twice the policy's
# authority over the reference (and twice its exploration in joint space).
# Everything else the same; the budget is the paper's 1 M paper steps (245,760 env steps).
scenario:
  control:
    weight: 0.4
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
  learning_rate: 1.0e-5
  normalize_rewards: true
  log_std_init: -4.0
  target_kl: 0.02
  gamma: 0.999
env:
  task: stairs
timesteps: 245760
