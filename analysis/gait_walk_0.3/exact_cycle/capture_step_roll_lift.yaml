# control.capture_step of the walking check (python -m drake_ferl.feasibility --capture-step):
# capture_step.yaml's footholds, with the swing foot's height held against the trunk's roll.
gain: 0.5
nominal_velocity: plan
roll_lift_gain: 1.5
roll_lift_hold: 0.15
