# III-D, issue 19's reference lever: the riser curriculum of stairs_curriculum.yaml on the
# stairs reference (configs/gait_stairs.yaml: the swing ankle lifts 26 mm, passes every
# feasibility check and walks alone) instead of the default gait (16 mm). Everything else as
# stairs_curriculum.yaml: w = 0.2, gamma 0.99, normalised rewards, initial std 0.05, the fall
# charge capped at 100 steps, riser curriculum from 2 mm by 1 mm at 30 % of an update's
# episodes reaching the top.
scenario:
  control: {weight: 0.2}
  gait:  # configs/gait_stairs.yaml, every field written out
    period: 0.968123
    step_length: 0.04768
    step_height: 0.0261462
    stance_width: 0.0100956
    stance_height: 0.196311
    stance_x: 0.016
    sway_amplitude: 0.023
    double_support_ratio: 0.337789
    sway_phase: 0.43
    ramp_time: 0.968123
ppo:
  normalize_rewards: true
  log_std_init: -3.0
env:
  task: stairs
  fall_charge_cap: 100
stairs_curriculum: {enabled: true, start_rise: 0.002, step: 0.001, promote_at: 0.3}
timesteps: 1000000
