# III-D, issue 19's stairs reference for training, with a riser curriculum: the riser curriculum of
# stairs_high_lift.yaml on a reference that climbs the task's flight alone: the gait
# configs/stairs_reference_gait.yaml (gait_stairs slowed to a 1.1 s cycle with 40 % double
# support) following the stairs plan configs/stairs_reference_plan.yaml (control.stairs_plan;
# its fields are explained there): the plan's trunk calibrated to the measured one, each
# touchdown shifted so the whole sole lands on one tread (three per tread), the swing at its
# new tread's height early and lifted 10 mm more, the trunk 10 mm lower on the flight, moving
# over the new stance foot along a spline. Still feedforward (a function of time); on flat
# ground the plan changes nothing.
# What the reference does alone (analysis/stairs_reference/README.md, python
# analysis/stairs_reference/evaluate_plan.py --gait drake_ferl/configs/stairs_reference_gait.yaml
# --plan-file drake_ferl/configs/stairs_reference_plan.yaml --rises 0.006 0.010 0.015
# --episodes 10 --seed S, S = 7000, 8000, 9000): it reaches the top of the 15 mm flight 28 of
# 30 times, of 10 mm steps 14 of 30, of 6 mm steps 23 of 30. The feasibility pass
# (python -m drake_ferl.feasibility --gait drake_ferl/configs/stairs_reference_gait.yaml
# --task stairs --stairs-plan drake_ferl/configs/stairs_reference_plan.yaml) puts every sole
# on a tread and clears every edge, but the long steps need 1.42 N m at a stance ankle in the
# nominal motion, over the 1.373 N m servo (the simulated robot climbs anyway).
# Everything else as stairs_high_lift.yaml: w = 0.2, gamma 0.99, normalised rewards, initial
# std 0.05, the fall charge capped at 100 steps, riser curriculum from 2 mm by 1 mm at 30 %.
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
  fall_charge_cap: 100
stairs_curriculum: {enabled: true, start_rise: 0.002, step: 0.001, promote_at: 0.3}
timesteps: 1000000
