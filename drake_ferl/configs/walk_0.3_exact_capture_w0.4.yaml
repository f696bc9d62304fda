# walk_0.3_exact_capture.yaml with w = 0.4 (a variant): twice the policy's authority over the
# reference, so that its corrections can lengthen the stride by twice as much; at w = 0.2
# FERL walked at 0.214 m/s on a reference that walks at 0.193 m/s (ferl_walk_feasible). The
# exploration noise in joint space is kept (std 0.025 x w 0.4 = 0.05 x 0.2 = 0.01 rad). At
# Table I's learning rate the first PPO update threw it over (training episodes 8.4 s, then
# 0.3-0.4 s: analysis/gait_walk_0.3/exact_cycle/ferl_capture_w0.4/progress_lr3e-4.csv), so
# learning rate 1e-4 and target_kl 0.05, as walk_0.3_w0.4.yaml.
base: walk_0.3_exact_capture.yaml
scenario:
  control: {weight: 0.4}
ppo: {log_std_init: -3.69, learning_rate: 1.0e-4, target_kl: 0.05}
timesteps: 400000
