# III-D, issue 19, the exploration and discount levers together on the feasible stairs
# reference (configs/stairs_feasible_gait.yaml + stairs_feasible_plan.yaml, 1.3 s; alone it
# reaches the top of the 15 mm flight 6 of 10 times): std 0.018 (log_std_init -4) and
# target_kl 0.02 as stairs_reference_direct_lownoise.yaml, whose training slid from 51 % to
# 3 % of its episodes reaching the top while a fall with the cap of 100 steps cost less than
# the climb; here the fall pays every step it cuts off and gamma is 0.999 (20 s of
# look-ahead, against the climb's 16.6 s). Under std 0.05 (stairs_feasible_gamma999.yaml)
# most training episodes fell near the first riser (5-6 s), so the climb was rarely seen.
# Budget: the issue's limit, 1 M env steps (4 M paper steps).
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
  log_std_init: -4.0
  target_kl: 0.02
  gamma: 0.999
env:
  task: stairs
timesteps: 1000000
