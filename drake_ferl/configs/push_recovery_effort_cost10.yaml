# push_recovery_effort.yaml with a saturation cost of 10 instead of 4 per saturated step.
base: push_recovery_effort.yaml
env: {saturation_cost: 10.0}
