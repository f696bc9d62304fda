# The first foothold plan (issue 19), on configs/gait_stairs.yaml: the stairs reference plan
# before the slower gait and the trunk spline (analysis/stairs_reference/README.md, section 3).
enabled: true
speed_ratio: 0.92
x_offset: -0.045
footholds: true
edge_margin: 0.015
per_tread: 3
rise_fraction: 0.4
edge_lift: 0.01
flight_crouch: 0.01
transfer: 0.75
trunk_share: 0.3
