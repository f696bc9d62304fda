# The stairs reference's plan (stairs_reference_plan.yaml) on the 1.3 s gait
# (configs/stairs_feasible_gait.yaml): only the plan's trunk speed differs, calibrated to the
# slower gait walking alone on flat ground (python analysis/stairs_reference/calibrate.py
# --gait drake_ferl/configs/stairs_feasible_gait.yaml: speed_ratio 0.8592, x_offset -0.0096 m,
# residual sd 6.1 mm; the offset is left at the 1.1 s plan's 0). Alone it reaches the top of
# the 15 mm flight 6 of 10 times (python -m drake_ferl.evaluate --reference-only --gait
# drake_ferl/configs/stairs_feasible_gait.yaml --stairs-plan
# drake_ferl/configs/stairs_feasible_plan.yaml --task stairs --episodes 10; seeds 1000-1009).
enabled: true
speed_ratio: 0.859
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
