scenario:
  gait:
    period: 0.5
    step_length: 0.0725
    step_height: 0.012
    stance_width: 0.01398
    stance_height: 0.205
    stance_x: 0.00689
    sway_amplitude: 0.018
    double_support_ratio: 0.0
    sway_phase: 0.3062
    ramp_time: 0.5
    trunk_plan: zmp
    zmp_corrections: 2
    zmp_cycle: exact
    swing_ramp: 0.15
    swing_space: joint
  sim:
    time_step: 0.005
    control_period: 0.02
    contact_approximation: lagged
    terrain: flat
    stairs:
      rise: 0.015
      run: 0.14
      count: 5
      start_x: 0.25
      width: 0.6
      direction: up
    sdf: khr3hv.sdf
    servo_torque_speed: false
  control:
    weight: 0.2
    reference: true
    span_fraction: 0.5
    capture_step:
      enabled: true
      gain: 0.5
      max_forward: 0.02
      max_backward: null
      max_sideways: 0.015
      timing_gain: 0.0
      timing_deadband: 0.1
      max_speedup: 0.5
      reverse_gain: 0.0
      max_reverse: 2.0
      nominal_velocity: plan
      roll_lift_gain: 1.5
      roll_lift_hold: 0.15
    stairs_plan:
      enabled: false
      speed_ratio: 1.0
      x_offset: 0.0
      footholds: false
      edge_margin: 0.01
      per_tread: 0
      rise_fraction: 1.0
      edge_lift: 0.0
      soft_landing: false
      shift_delay: 0.0
      flight_crouch: 0.0
      trunk_spline: false
      transfer: 0.0
      trunk_share: 0.5
  fall:
    min_height: 0.12
    max_tilt: 0.7854
  initial_joint_noise: 0.02
env:
  task: walk
  reward: straight
  episode_seconds: 25.0
  target_speed: 0.3
  include_phase: false
  perturbation:
    enabled: false
    force_min: 10.0
    force_max: 300.0
    duration: 0.005
    pushes_per_cycle: 1
    axes: xyz
    every_cycles: 1
    calm_fraction: 0.0
  randomization:
    enabled: false
    ground_friction_scale:
    - 0.6
    - 1.4
    trunk_mass_scale:
    - 0.85
    - 1.15
    trunk_com_offset: 0.01
    servo_kp_scale:
    - 0.8
    - 1.2
    servo_kd_scale:
    - 0.8
    - 1.2
    latency_probability: 0.5
  end_at_top: true
  charge_falls: true
  fall_charge_cap: null
  saturation_cost: 1.0
  saturation_grace: 0.0
ppo:
  buffer_size: 20480
  batch_size: 2048
  learning_rate: 0.0003
  ent_coef: 0.005
  clip_range: 0.2
  gae_lambda: 0.95
  n_epochs: 4
  gamma: 0.99
  hidden_units: 512
  hidden_layers: 3
  log_std_init: -1.9
  normalize_observations: true
  normalize_rewards: false
  target_kl: null
  torch_threads: 2
  noise_correlation_time: 0.0
  symmetric_policy: false
timesteps: 655360
n_envs: 4
workers: 2
seed: 0
checkpoint_every: 40960
push_curriculum:
  enabled: false
  start_force_max: 50.0
  step: 25.0
  promote_at: 0.5
stairs_curriculum:
  enabled: false
  start_rise: 0.002
  step: 0.001
  promote_at: 0.3
init_from: analysis/policies/ferl_walk_fast_feasible_v1
init_reset_std: true
