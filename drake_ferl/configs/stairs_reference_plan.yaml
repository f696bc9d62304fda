# The stairs reference's plan (issue 19; control.stairs_plan, on the gait
# configs/stairs_reference_gait.yaml). Feedforward, a function of time; on flat ground it is
# the gait itself. Measured and chosen in analysis/stairs_reference/README.md:
# - speed_ratio, x_offset: the plan's trunk is the measured one (the gait alone walks at 0.894
#   of its nominal speed on flat ground: analysis/stairs_reference/calibrate.py gives 0.8943
#   and -0.0013 m);
# - footholds, per_tread 3, edge_margin: each touchdown is shifted so the whole sole lands on
#   one tread, 15 mm from both edges, three touchdowns per tread;
# - rise_fraction, edge_lift: a rising swing is at its new tread's height after 40 % of the
#   swing and lifted 10 mm more until late in it;
# - flight_crouch, transfer, trunk_spline, trunk_share: on the flight the trunk lowers 10 mm
#   (reach for the long steps), moves 75 % of the way over the new stance foot in each double
#   support along a spline that keeps moving through touchdown (the smoothstep that stopped
#   there needed 1.60 N m at a stance ankle, the spline 1.42), and rises with 30 % of the
#   difference when one foot is a riser higher.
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
