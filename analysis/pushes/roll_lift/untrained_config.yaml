scenario:
  gait:
    period: 0.69
    step_length: 0.047
    step_height: 0.016
    stance_width: 0.0102
    stance_height: 0.205
    stance_x: 0.0055
    sway_amplitude: 0.015
    double_support_ratio: 0.31
    sway_phase: 0.45
    ramp_time: 0.69
    trunk_plan: sinusoid
    swing_ramp: null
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
      gain: 1.0
      max_forward: 0.02
      max_backward: null
      max_sideways: 0.015
      timing_gain: 2.0
      timing_deadband: 0.1
      max_speedup: 0.5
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
  reward: servo_effort
  episode_seconds: 5.0
  target_speed: 0.3
  include_phase: false
  perturbation:
    enabled: true
    force_min: 10.0
    force_max: 175.0
    duration: 0.005
    pushes_per_cycle: 1
    axes: xyz
    every_cycles: 1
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
  saturation_cost: 10.0
  saturation_grace: 0.4
ppo:
  buffer_size: 20480
  batch_size: 2048
  learning_rate: 0.0001
  ent_coef: 0.005
  clip_range: 0.2
  gae_lambda: 0.95
  n_epochs: 4
  gamma: 0.99
  hidden_units: 512
  hidden_layers: 3
  log_std_init: -3.5
  normalize_observations: true
  normalize_rewards: false
  target_kl: 0.05
  torch_threads: 2
  noise_correlation_time: 0.05
timesteps: 800000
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
init_from: analysis/pushes/recovery_timing/run_1.2M/policy_491k
init_reset_std: true
