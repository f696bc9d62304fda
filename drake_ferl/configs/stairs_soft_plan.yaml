# The stairs reference's plan (configs/stairs_reference_plan.yaml, on the gait
# configs/stairs_reference_gait.yaml) with a soft landing: the edge lift's bump squared, so a
# rising foot is set down with no vertical speed instead of at 0.24 m/s. That speed's stop made
# a one-sample torque spike at each rising touchdown (the stance ankle's pitch, 1.418 of
# 1.373 N m), the only check the 1.1 s reference failed; with the soft landing every check of
# `python -m drake_ferl.feasibility --gait drake_ferl/configs/stairs_reference_gait.yaml
# --task stairs --stairs-plan drake_ferl/configs/stairs_soft_plan.yaml` passes (the ankle's
# peak 1.365 N m). Alone it reaches the top of the 15 mm flight 20 of 25 times (seeds
# 7000-7009, 7100-7109, 2000-2004), the 1.3 s feasible reference 4 of 15 (7000-7009, 2000-2004).
# Since the pass checks the flight's joint rates (stairs_joint_rates, 2026-12-18) it fails
# them: the knees at 14.7 rad/s, twice the servo's 7.48 (analysis/REPORT.md, III-D).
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
soft_landing: true
