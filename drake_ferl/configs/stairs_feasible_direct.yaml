# III-D, issue 19: FERL w = 0.2 on the stairs reference that the feasibility pass accepts on
# flat ground and on the flight (configs/stairs_feasible_gait.yaml, a 1.3 s cycle, with
# configs/stairs_feasible_plan.yaml; alone it reaches the top of the 15 mm flight 6 of 10
# times), trained on the task's flight from the start as stairs_reference_direct.yaml (the
# 1.1 s reference, 3 % over the servo's torque on the flight): normalised rewards, std 0.05,
# the fall charge capped at 100 steps, gamma 0.99, 500 k env steps.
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
env:
  task: stairs
  fall_charge_cap: 100
timesteps: 500000
