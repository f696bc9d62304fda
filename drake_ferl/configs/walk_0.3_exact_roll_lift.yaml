# walk_0.3_exact_capture.yaml with the swing foot held up against the trunk's roll
# (control.capture_step.roll_lift_gain, a variant). Without it the swing foot lands a sixth
# of a swing early and the unloaded stance foot is swept back, a sixth of the stride lost;
# with it the reference walks faster after its start-up, at some cost in how often it stays up
# (analysis/gait_walk_0.3/exact_cycle/roll_lift/).
base: walk_0.3_exact_capture.yaml
scenario:
  control:
    capture_step: {enabled: true, gain: 0.5, nominal_velocity: plan, roll_lift_gain: 1.5,
                   roll_lift_hold: 0.15}
