# III-D, issue 19, the exploration lever on stairs_reference_direct.yaml: std 0.018
# (log_std_init -4) and target_kl 0.02 instead of std 0.05. The stairs reference alone reaches
# the top of the 15 mm flight 8 of 10 times (seeds 1000-1009), but under std 0.05 action noise
# only 5-21 % of the training episodes did, and after the paper's budget (245,760 env steps)
# the std-0.05 policy reached it 0 of 10 times, falling at 7-10 s: the noise hid the climb
# that the policy was to refine. The budget is the paper's 1 M steps (245,760 env steps);
# everything else as stairs_reference_direct.yaml.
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
  log_std_init: -4.0
  target_kl: 0.02
env:
  task: stairs
  fall_charge_cap: 100
timesteps: 245760
