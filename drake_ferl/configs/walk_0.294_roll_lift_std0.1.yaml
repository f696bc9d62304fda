# walk_0.294_roll_lift_std0.15.yaml at std 0.1: does the longer step want less noise?
base: walk_0.294_roll_lift_std0.15.yaml
ppo: {log_std_init: -2.3}
