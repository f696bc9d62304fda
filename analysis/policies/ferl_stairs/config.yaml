scenario:
  gait:
    period: 1.1
    step_length: 0.04768
    step_height: 0.0261462
    stance_width: 0.0100956
    stance_height: 0.196311
    stance_x: 0.016
    sway_amplitude: 0.023
    double_support_ratio: 0.4
    sway_phase: 0.43
    ramp_time: 1.1
    trunk_plan: sinusoid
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
  control:
    weight: 0.2
    reference: true
    span_fraction: 0.5
    capture_step:
      enabled: false
      gain: 1.0
      max_forward: 0.02
      max_sideways: 0.015
    stairs_plan:
      enabled: true
      speed_ratio: 0.894
      x_offset: 0.0
      footholds: true
      edge_margin: 0.015
      per_tread: 3
      rise_fraction: 0.4
      edge_lift: 0.01
      soft_landing: true
      shift_delay: 0.0
      flight_crouch: 0.01
      trunk_spline: true
      transfer: 0.75
      trunk_share: 0.3
  fall:
    min_height: 0.12
    max_tilt: 0.7854
  initial_joint_noise: 0.02
env:
  task: stairs
  reward: paper
  episode_seconds: 25.0
  target_speed: 0.3
  include_phase: false
  perturbation:
    enabled: false
    force_min: 10.0
    force_max: 300.0
    duration: 0.005
    pushes_per_cycle: 1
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
ppo:
  buffer_size: 20480
  batch_size: 2048
  learning_rate: 1.0e-05
  ent_coef: 0.005
  clip_range: 0.2
  gae_lambda: 0.95
  n_epochs: 4
  gamma: 0.999
  hidden_units: 512
  hidden_layers: 3
  log_std_init: -4.0
  normalize_observations: true
  normalize_rewards: true
  target_kl: 0.02
  torch_threads: 2
timesteps: 1000000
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
init_from: null
