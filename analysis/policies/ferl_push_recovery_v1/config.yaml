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
  fall:
    min_height: 0.12
    max_tilt: 0.7854
  initial_joint_noise: 0.02
env:
  task: walk
  reward: paper
  episode_seconds: 5.0
  target_speed: 0.3
  include_phase: false
  perturbation:
    enabled: true
    force_min: 10.0
    force_max: 200.0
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
  learning_rate: 0.0003
  ent_coef: 0.005
  clip_range: 0.2
  gae_lambda: 0.95
  n_epochs: 4
  gamma: 0.99
  hidden_units: 512
  hidden_layers: 3
  log_std_init: -1.0
  normalize_observations: true
  normalize_rewards: false
  target_kl: 0.02
  torch_threads: 2
timesteps: 600000
n_envs: 4
workers: 2
seed: 0
checkpoint_every: 40960
push_curriculum:
  enabled: true
  start_force_max: 50.0
  step: 25.0
  promote_at: 0.5
stairs_curriculum:
  enabled: false
  start_rise: 0.002
  step: 0.001
  promote_at: 0.3
init_from: analysis/policies/ferl_w0.2
