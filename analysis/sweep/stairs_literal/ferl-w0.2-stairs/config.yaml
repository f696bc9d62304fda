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
  target_kl: null
  torch_threads: 2
timesteps: 1000000
n_envs: 1
seed: 0
checkpoint_every: 40960
push_curriculum:
  enabled: false
  start_force_max: 50.0
  step: 25.0
  promote_at: 0.5
init_from: null
