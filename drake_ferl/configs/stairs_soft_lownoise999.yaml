# III-D, issue 19: FERL w = 0.2 on the 1.1 s stairs reference with the soft landing
# (configs/stairs_reference_gait.yaml + configs/stairs_soft_plan.yaml: every check of the
# feasibility pass on the flight passes; alone it reaches the top of the 15 mm flight 20 of 25
# times on seeds outside 1000-1009), the task's flight from the start. Levers: gamma 0.999
# (20 s of look-ahead; the climb takes 13.5 s), the fall charged for every step it cuts off,
# normalised rewards, std 0.018 (log_std_init -4) and target_kl 0.02. Budget: the issue's limit, 1 M env steps (4 M paper steps).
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
  normalize_rewards: true
  log_std_init: -4.0
  target_kl: 0.02
  gamma: 0.999
env:
  task: stairs
timesteps: 1000000
