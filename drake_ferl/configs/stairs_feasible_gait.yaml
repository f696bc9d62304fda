# The stairs reference's gait slowed to a 1.3 s cycle (stairs_reference_gait.yaml has 1.1 s):
# with configs/stairs_feasible_plan.yaml it passes every check of the feasibility pass on flat
# ground and on the 15 mm flight, the stance torques included (1.418 N m at 1.1 s, over the
# servo's 1.373; 1.358 here, at a stance ankle), and walks alone:
#   python -m drake_ferl.feasibility --gait drake_ferl/configs/stairs_feasible_gait.yaml
#     --task stairs --stairs-plan drake_ferl/configs/stairs_feasible_plan.yaml
# Found by a grid over period (1.1, 1.2, 1.3 s), double support (0.4, 0.45, 0.5) and the plan's
# transfer (0.6, 0.75, 0.9), with the 1.1 s plan's trunk speed: the only feasible cells were
# 1.3 s, 0.4, transfer 0.6 and 0.75 (a throwaway script over the feasibility CLI).
# Its balance margin on flat ground is thin (ZMP 0.0 mm inside the sole at 400 samples).
period: 1.3
step_length: 0.04768
step_height: 0.0261462
stance_width: 0.0100956
stance_height: 0.196311
stance_x: 0.016
sway_amplitude: 0.023
double_support_ratio: 0.40
sway_phase: 0.43
ramp_time: 1.3
