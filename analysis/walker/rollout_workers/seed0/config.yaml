scenario:
  gait:
    period: 0.6
    step_length: 0.08
    step_height: 0.03
    stance_width: 0.0177
    stance_height: 0.215
    stance_x: 0.0
    sway_amplitude: 0.01
    double_support_ratio: 0.5
    sway_phase: 0.0
    ramp_time: 0.8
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
  log_std_init: -3.0
  normalize_observations: true
  normalize_rewards: false
  target_kl: null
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
