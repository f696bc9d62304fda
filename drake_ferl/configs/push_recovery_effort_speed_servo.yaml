# Issue 18: the shipped push-recovery walker (analysis/policies/ferl_push_recovery) trained on
# with the servo held to its torque-speed curve (sim.servo_torque_speed: the KRS-2350's
# 7.48 rad/s no-load speed, its torque falling linearly to it). The simulated PD servo does not
# cap joint speed, and on the capped servo the shipped walker keeps little of its gains
# (forward/backward 67 % against 79 %, the schedule 3/20 against 14/20,
# analysis/pushes/recovery_shipped/targets_torque_speed_servo): its recoveries use joint speed
# the real servo lacks. Trained on the capped servo, a walker can only learn recoveries the
# robot could make. The rest as push_recovery_effort_grace.yaml.
base: push_recovery_effort_grace.yaml
init_from: analysis/policies/ferl_push_recovery
scenario:
  sim: {servo_torque_speed: true}
timesteps: 400000
