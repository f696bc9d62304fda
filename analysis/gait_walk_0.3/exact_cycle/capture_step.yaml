# control.capture_step of the walking check (python -m drake_ferl.feasibility --capture-step):
# capture-point footholds at half the capture offset, the zero error from the plan.
gain: 0.5
nominal_velocity: plan
