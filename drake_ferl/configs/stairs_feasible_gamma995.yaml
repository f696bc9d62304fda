# III-D, issue 19, the discount lever on the stairs reference that the feasibility pass
# accepts (configs/stairs_feasible_gait.yaml + stairs_feasible_plan.yaml, a 1.3 s cycle; alone
# it reaches the top of the 15 mm flight 6 of 10 times). At gamma 0.99 the discounted return
# looks about 100 control steps (2 s) ahead, where this reference's climb takes about 16.6 s,
# so a fall a few seconds ahead weighs little; gamma 0.995 looks 200 control steps (4 s) ahead.
# The fall pays the living cost of every step it cuts off (fall_charge_cap unset: with the cap
# of 100, a quick fall paid more than the slow climb, REPORT III-D). Everything else as
# stairs_feasible_direct.yaml; the budget is the issue's limit, 1 M env steps (4 M paper steps).
scenario:
  control:
    weight: 0.2
    stairs_plan:  # configs/stairs_feasible_plan.yaml, every field written out
      enabled: true
      speed_ratio: 0.859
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
  gait:  # configs/stairs_feasible_gait.yaml, every field written out
    period: 1.3
    step_length: 0.04768
    step_height: 0.0261462
    stance_width: 0.0100956
    stance_height: 0.196311
    stance_x: 0.016
    sway_amplitude: 0.023
    double_support_ratio: 0.40
    sway_phase: 0.43
    ramp_time: 1.3
ppo:
  normalize_rewards: true
  log_std_init: -3.0
  gamma: 0.995
env:
  task: stairs
timesteps: 1000000
