# walk_0.3_exact_0.27.yaml with the gait phase observed (env.include_phase), so that the
# policy can time its corrections within the stride: the reference alone falls after 1.8-2.3 s,
# and a correction that keeps it up must act at the right moment of each step.
base: walk_0.3_exact_0.27.yaml
env: {include_phase: true}
