# III-D, issue 19, the fall-charge lever on stairs_reference_direct.yaml: a fall pays the
# living cost of every step it cuts off (env.fall_charge_cap unset) instead of at most 100.
# With the cap, a fall at 1.5 s returned about -290 and the reference's slow climb -350 to
# -490, so the trainings learned to fall (REPORT III-D); uncapped, a fall at 1.5 s costs
# about -2400. The paper's budget, 245,760 env steps; everything else as
# stairs_reference_direct.yaml (the 1.1 s stairs reference, the 15 mm flight from the start).
scenario:
  control:
    weight: 0.2
    stairs_plan:  # configs/stairs_reference_plan.yaml, every field written out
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
  log_std_init: -3.0
env:
  task: stairs
timesteps: 245760
