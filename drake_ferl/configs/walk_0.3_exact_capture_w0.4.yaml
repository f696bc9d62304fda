# walk_0.3_exact_capture.yaml with w = 0.4 (a variant): twice the policy's authority over the
# reference, so that its corrections can lengthen the stride by twice as much; at w = 0.2
# FERL walked at 0.214 m/s on a reference that walks at 0.193 m/s (ferl_walk_feasible). The
# exploration noise in joint space is kept (std 0.025 x w 0.4 = 0.05 x 0.2 = 0.01 rad).
base: walk_0.3_exact_capture.yaml
scenario:
  control: {weight: 0.4}
ppo: {log_std_init: -3.69}
timesteps: 400000
