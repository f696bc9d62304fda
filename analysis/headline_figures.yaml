# The headline figures of README.md and REPORT.md, each with the command that measures it from
# a shipped policy folder (python -m drake_ferl.<command>), the value REPORT.md states and the
# interval that still bears its verdict out. `python -m drake_ferl.verify` re-runs them all;
# REPORT.md shows this list as a table (`python -m drake_ferl.verify --table`).
# Intervals: for a count of k in n episodes, the Wilson 95 % interval of k/n; for a speed,
# +-5 %; for a drift or a gait measure, the bound that the verdict states.
# A figure measured at another commit than the file's names it (commit:).
# Seeds: evaluate's 1000-1009 (push_ceiling's 1000-1019), which neither training (envs seeded
# from 0 up) nor checkpoint selection (promote's validation seeds from 2000) used.
date: "2026-12-17"
commit: "7d7a0e7"  # the code that measured them (the policies' own training commits: their git.txt)
figures:
  - claim: walker
    what: "main job's walker (fast gait, FERL w = 0.2): share of 10 episodes of 25 s it stays up"
    command: evaluate analysis/policies/ferl_walk_w0.2 --episodes 10
    value: [mean, survived_fraction]
    stated: 1.0
    interval: [0.722, 1.0]
    format: ".2f"
  - claim: walker
    what: "main job's walker: mean forward speed [m/s]"
    command: evaluate analysis/policies/ferl_walk_w0.2 --episodes 10
    value: [mean, mean_vx]
    stated: 0.278
    interval: [0.264, 0.292]
  - claim: walker
    what: "main job's walker: mean sideways drift over 25 s [m] (at most 0.5)"
    command: evaluate analysis/policies/ferl_walk_w0.2 --episodes 10
    value: [mean, lateral_drift]
    stated: 0.217
    interval: [0.0, 0.5]
  - claim: III-C
    what: "its pushed twin: share of 20 episodes that survive 25 s of pushes of 10-50 N once per cycle"
    command: push_ceiling analysis/policies/ferl_walk_push_w0.2 analysis/policies/ferl_walk_w0.2 --reference-only --gait drake_ferl/configs/gait_fast.yaml --ceilings 50 --episodes 20
    value: [policies, ferl_walk_push_w0.2, "0", p]
    stated: 0.75
    interval: [0.531, 0.888]
    format: ".2f"
  - claim: III-C
    what: "its flat-trained twin, the same pushes"
    command: push_ceiling analysis/policies/ferl_walk_push_w0.2 analysis/policies/ferl_walk_w0.2 --reference-only --gait drake_ferl/configs/gait_fast.yaml --ceilings 50 --episodes 20
    value: [policies, ferl_walk_w0.2, "0", p]
    stated: 0.35
    interval: [0.181, 0.567]
    format: ".2f"
  - claim: III-C
    what: "the fast gait alone, the same pushes"
    command: push_ceiling analysis/policies/ferl_walk_push_w0.2 analysis/policies/ferl_walk_w0.2 --reference-only --gait drake_ferl/configs/gait_fast.yaml --ceilings 50 --episodes 20
    value: [policies, reference, "0", p]
    stated: 0.0
    interval: [0.0, 0.161]
    format: ".2f"
  - claim: III-A
    what: "FERL w = 0.2 (default gait, seed 0): correlation of the joints with the reference"
    command: gait_quality analysis/policies/ferl_w0.2 analysis/policies/plain_rl --reference-only --html-seconds 0
    value: [policies, ferl_w0.2, reference_correlation]
    stated: 0.953
    interval: [0.9, 1.0]
  - claim: III-A
    what: "FERL w = 0.2: share of the command's power above 5 Hz (shaking)"
    command: gait_quality analysis/policies/ferl_w0.2 analysis/policies/plain_rl --reference-only --html-seconds 0
    value: [policies, ferl_w0.2, command_high_frequency_fraction]
    stated: 0.018
    interval: [0.0, 0.05]
  - claim: III-A
    what: "FERL w = 0.2: share of the time a servo is at its torque limit"
    command: gait_quality analysis/policies/ferl_w0.2 analysis/policies/plain_rl --reference-only --html-seconds 0
    value: [policies, ferl_w0.2, torque_saturated_fraction]
    stated: 0.0
    interval: [0.0, 0.05]
  - claim: III-A
    what: "plain RL (seed 0): correlation of the joints with the reference"
    command: gait_quality analysis/policies/ferl_w0.2 analysis/policies/plain_rl --reference-only --html-seconds 0
    value: [policies, plain_rl, reference_correlation]
    stated: -0.020
    interval: [-0.3, 0.3]
  - claim: III-A
    what: "plain RL: share of the command's power above 5 Hz (shaking)"
    command: gait_quality analysis/policies/ferl_w0.2 analysis/policies/plain_rl --reference-only --html-seconds 0
    value: [policies, plain_rl, command_high_frequency_fraction]
    stated: 0.662
    interval: [0.3, 1.0]
  - claim: III-A
    what: "plain RL: share of the time a servo is at its torque limit"
    command: gait_quality analysis/policies/ferl_w0.2 analysis/policies/plain_rl --reference-only --html-seconds 0
    value: [policies, plain_rl, torque_saturated_fraction]
    stated: 0.867
    interval: [0.5, 1.0]
  - claim: III-A
    what: "FERL w = 0.2: share of 10 episodes of 25 s it stays up"
    command: evaluate analysis/policies/ferl_w0.2 --episodes 10
    value: [mean, survived_fraction]
    stated: 1.0
    interval: [0.722, 1.0]
    format: ".2f"
  - claim: III-A
    what: "FERL w = 0.2: mean forward speed [m/s]"
    command: evaluate analysis/policies/ferl_w0.2 --episodes 10
    value: [mean, mean_vx]
    stated: 0.139
    interval: [0.132, 0.146]
  - claim: III-A
    what: "plain RL: share of 10 episodes of 25 s it stays up"
    command: evaluate analysis/policies/plain_rl --episodes 10
    value: [mean, survived_fraction]
    stated: 1.0
    interval: [0.722, 1.0]
    format: ".2f"
  - claim: III-A
    what: "plain RL: mean forward speed [m/s] (it stands and shuffles)"
    command: evaluate analysis/policies/plain_rl --episodes 10
    value: [mean, mean_vx]
    stated: 0.013
    interval: [-0.05, 0.05]
  - claim: III-B
    what: "FERL w = 0.2: paper steps until its smoothed training reward passes plain RL's best (113.9)"
    command: curves analysis/policies/ferl_w0.2 analysis/policies/plain_rl --level-of plain_rl
    value: [ferl_w0.2, paper_steps_to_level]
    stated: 81920
    interval: [0, 1000000]
    format: ".0f"
  - claim: III-B
    what: "plain RL: paper steps until it reaches its own best"
    command: curves analysis/policies/ferl_w0.2 analysis/policies/plain_rl --level-of plain_rl
    value: [plain_rl, paper_steps_to_level]
    stated: 4014080
    interval: [2000000, 4014080]
    format: ".0f"
  - claim: III-B
    what: "FERL w = 0.2: paper steps to 95 % of its maximum (the paper: 0.9 M)"
    command: curves analysis/policies/ferl_w0.2 analysis/policies/plain_rl --level-of plain_rl
    value: [ferl_w0.2, paper_steps_to_95pct_of_max]
    stated: 3768320
    interval: [3000000, 4014080]
    format: ".0f"
  - claim: III-C
    what: "FERL w = 0.2 (default gait): share of 20 episodes that survive 25 s of pushes of 10-75 N once per cycle"
    command: push_ceiling analysis/policies/ferl_w0.2 --reference-only --ceilings 75 --episodes 20
    value: [policies, ferl_w0.2, "0", p]
    stated: 0.85
    interval: [0.64, 0.948]
    format: ".2f"
  - claim: III-C
    what: "the default gait alone, the same pushes"
    command: push_ceiling analysis/policies/ferl_w0.2 --reference-only --ceilings 75 --episodes 20
    value: [policies, reference, "0", p]
    stated: 0.0
    interval: [0.0, 0.161]
    format: ".2f"
  - claim: III-C
    what: "FERL w = 0.2 trained with the paper's pushes (seed 0): share of 10 flat episodes of 25 s it stays up"
    command: evaluate analysis/policies/ferl_w0.2_push --episodes 10
    value: [mean, survived_fraction]
    stated: 1.0
    interval: [0.722, 1.0]
    format: ".2f"
  - claim: III-C
    what: "plain RL trained with the paper's pushes (seed 0): the same"
    command: evaluate analysis/policies/plain_rl_push --episodes 10
    value: [mean, survived_fraction]
    stated: 0.1
    interval: [0.018, 0.404]
    format: ".2f"
  - claim: III-C
    what: "Figure 8: FERL w = 0.2 trained with pushes, the maximum of its smoothed training reward"
    command: curves analysis/policies/ferl_w0.2_push analysis/policies/plain_rl_push
    value: [ferl_w0.2_push, max_reward]
    stated: 174.9
    interval: [132.0, 300.0]
    format: ".1f"
  - claim: III-C
    what: "Figure 8: plain RL trained with pushes, the same (FERL's is about twice it)"
    command: curves analysis/policies/ferl_w0.2_push analysis/policies/plain_rl_push
    value: [plain_rl_push, max_reward]
    stated: 87.9
    interval: [40.0, 117.0]
    format: ".1f"
  - claim: III-C
    what: "FERL w = 0.2 trained with the paper's pushes: share of 20 episodes that survive 25 s of pushes of 10-50 N once per cycle"
    command: push_ceiling analysis/policies/ferl_w0.2 analysis/policies/ferl_w0.2_push analysis/policies/plain_rl analysis/policies/plain_rl_push --ceilings 50 --episodes 20
    value: [policies, ferl_w0.2_push, "0", p]
    stated: 0.5
    interval: [0.299, 0.701]
    format: ".2f"
  - claim: III-C
    what: "FERL w = 0.2 trained on flat ground, the same pushes"
    command: push_ceiling analysis/policies/ferl_w0.2 analysis/policies/ferl_w0.2_push analysis/policies/plain_rl analysis/policies/plain_rl_push --ceilings 50 --episodes 20
    value: [policies, ferl_w0.2, "0", p]
    stated: 1.0
    interval: [0.839, 1.0]
    format: ".2f"
  - claim: III-C
    what: "plain RL trained on flat ground, the same pushes"
    command: push_ceiling analysis/policies/ferl_w0.2 analysis/policies/ferl_w0.2_push analysis/policies/plain_rl analysis/policies/plain_rl_push --ceilings 50 --episodes 20
    value: [policies, plain_rl, "0", p]
    stated: 0.25
    interval: [0.112, 0.469]
    format: ".2f"
  - claim: III-C
    what: "plain RL trained with the paper's pushes, the same pushes"
    command: push_ceiling analysis/policies/ferl_w0.2 analysis/policies/ferl_w0.2_push analysis/policies/plain_rl analysis/policies/plain_rl_push --ceilings 50 --episodes 20
    value: [policies, plain_rl_push, "0", p]
    stated: 0.0
    interval: [0.0, 0.161]
    format: ".2f"
  - claim: III-C
    what: "push-recovery walker (issue 18): share of 100 single pushes forward or backward, 10-175 N x 5 ms, survived (target 0.9)"
    command: montecarlo analysis/policies/ferl_push_recovery analysis/policies/ferl_w0.2 --reference-only --trials 100 --seed 8000 --force-range 10 175 --directions x+ x- --horizon 5
    value: [policies, ferl_push_recovery, survival, p]
    stated: 0.79
    interval: [0.700, 0.858]
    format: ".2f"
    commit: "6490c0e"
  - claim: III-C
    what: "the same walker, sideways pushes 10-100 N x 5 ms (target 0.9)"
    command: montecarlo analysis/policies/ferl_push_recovery analysis/policies/ferl_w0.2 --reference-only --trials 100 --seed 8000 --force-range 10 100 --directions y+ y- --horizon 5
    value: [policies, ferl_push_recovery, survival, p]
    stated: 0.97
    interval: [0.915, 0.990]
    format: ".2f"
    commit: "6490c0e"
  - claim: III-C
    what: "the same walker, the paper's schedule for 25 s up to 100 N: share of 20 episodes (target 0.9)"
    command: push_ceiling analysis/policies/ferl_push_recovery analysis/policies/ferl_w0.2 --ceilings 100 --episodes 20
    value: [policies, ferl_push_recovery, "0", p]
    stated: 0.70
    interval: [0.481, 0.855]
    format: ".2f"
    commit: "6490c0e"
  - claim: III-D
    what: "FERL w = 0.2 with the riser curriculum (seed 0): share of 10 episodes reaching the top of 6 mm steps"
    command: evaluate analysis/policies/ferl_w0.2_stairs_curriculum --episodes 10 --rise 0.006
    value: [mean, reached_top_fraction]
    stated: 1.0
    interval: [0.722, 1.0]
    format: ".2f"
  - claim: III-D
    what: "the same, 7 mm steps"
    command: evaluate analysis/policies/ferl_w0.2_stairs_curriculum --episodes 10 --rise 0.007
    value: [mean, reached_top_fraction]
    stated: 0.9
    interval: [0.596, 0.982]
    format: ".2f"
  - claim: III-D
    what: "the same, the task's 15 mm steps"
    command: evaluate analysis/policies/ferl_w0.2_stairs_curriculum --episodes 10
    value: [mean, reached_top_fraction]
    stated: 0.0
    interval: [0.0, 0.278]
    format: ".2f"
  - claim: III-D
    what: "the default gait alone, 6 mm steps"
    command: evaluate --reference-only --task stairs --rise 0.006 --episodes 10
    value: [mean, reached_top_fraction]
    stated: 0.2
    interval: [0.057, 0.51]
    format: ".2f"
  - claim: III-D
    what: "the default gait alone, 7 mm steps"
    command: evaluate --reference-only --task stairs --rise 0.007 --episodes 10
    value: [mean, reached_top_fraction]
    stated: 0.0
    interval: [0.0, 0.278]
    format: ".2f"
  - claim: III-D
    what: "FERL w = 0.2 on the stairs reference (gait_stairs.yaml, issue 19): share of 10 episodes reaching the top of 10 mm steps"
    command: evaluate analysis/policies/ferl_w0.2_stairs_high_lift --episodes 10 --rise 0.01
    value: [mean, reached_top_fraction]
    stated: 0.7
    interval: [0.397, 0.892]
    format: ".2f"
    commit: "e182781"
  - claim: III-D
    what: "the same, the task's 15 mm steps"
    command: evaluate analysis/policies/ferl_w0.2_stairs_high_lift --episodes 10
    value: [mean, reached_top_fraction]
    stated: 0.0
    interval: [0.0, 0.278]
    format: ".2f"
    commit: "e182781"
  - claim: III-D
    what: "FERL w = 0.2 on the soft-landing stairs reference (ferl_stairs, 0.90 M paper steps, issue 19): share of 10 episodes reaching the top of the task's 15 mm flight"
    command: evaluate analysis/policies/ferl_stairs --episodes 10
    value: [mean, reached_top_fraction]
    stated: 1.0
    interval: [0.722, 1.0]
    format: ".2f"
    commit: "b8ba417"
  - claim: III-D
    what: "its reference alone (stairs_reference_gait.yaml + stairs_soft_plan.yaml), the same 15 mm flight"
    command: evaluate --reference-only --gait drake_ferl/configs/stairs_reference_gait.yaml --stairs-plan drake_ferl/configs/stairs_soft_plan.yaml --task stairs --episodes 10
    value: [mean, reached_top_fraction]
    stated: 0.6
    interval: [0.313, 0.832]
    format: ".2f"
    commit: "572a481"
  - claim: servo
    what: "on a servo held to its torque-speed line (sim.servo_torque_speed, a variant): the main job's walker, share of 10 episodes of 25 s it stays up"
    command: evaluate analysis/policies/ferl_walk_w0.2 --episodes 10 --torque-speed-servo
    value: [mean, survived_fraction]
    stated: 0.0
    interval: [0.0, 0.278]
    format: ".2f"
    commit: "f8fea5c"
  - claim: servo
    what: "the same servo: FERL w = 0.2 on the default gait (ferl_w0.2), share of 10 episodes of 25 s it stays up"
    command: evaluate analysis/policies/ferl_w0.2 --episodes 10 --torque-speed-servo
    value: [mean, survived_fraction]
    stated: 1.0
    interval: [0.722, 1.0]
    format: ".2f"
    commit: "f8fea5c"
  - claim: servo
    what: "the same servo: ferl_stairs, share of 10 episodes reaching the top of the 15 mm flight"
    command: evaluate analysis/policies/ferl_stairs --episodes 10 --torque-speed-servo
    value: [mean, reached_top_fraction]
    stated: 0.0
    interval: [0.0, 0.278]
    format: ".2f"
    commit: "f8fea5c"
  - claim: walker
    what: "the walker whose reference passes the whole feasibility pass (ferl_walk_feasible: exact ZMP cycle with capture-step feedback): share of 10 episodes of 25 s it stays up"
    command: evaluate analysis/policies/ferl_walk_feasible --episodes 10
    value: [mean, survived_fraction]
    stated: 0.9
    interval: [0.596, 0.982]
    format: ".2f"
    commit: "34a9bd1"
  - claim: walker
    what: "the same walker: mean forward speed [m/s]"
    command: evaluate analysis/policies/ferl_walk_feasible --episodes 10
    value: [mean, mean_vx]
    stated: 0.214
    interval: [0.203, 0.225]
    commit: "34a9bd1"
  - claim: walker
    what: "the faster walker whose reference passes the whole feasibility pass (ferl_walk_roll_lift: the same reference with the roll lift): share of 10 episodes of 25 s it stays up"
    command: evaluate analysis/policies/ferl_walk_roll_lift --episodes 10
    value: [mean, survived_fraction]
    stated: 1.0
    interval: [0.722, 1.0]
    format: ".2f"
    commit: "088c476"
  - claim: walker
    what: "the same walker: mean forward speed [m/s]"
    command: evaluate analysis/policies/ferl_walk_roll_lift --episodes 10
    value: [mean, mean_vx]
    stated: 0.238
    interval: [0.226, 0.250]
    commit: "088c476"
  - claim: walker
    what: "the same walker: mean sideways drift over 25 s [m] (at most 0.5)"
    command: evaluate analysis/policies/ferl_walk_roll_lift --episodes 10
    value: [mean, lateral_drift]
    stated: 0.174
    interval: [0.0, 0.5]
    commit: "088c476"
  - claim: walker
    what: "the fastest walker whose reference passes the whole feasibility pass (ferl_walk_fast_feasible: the roll-lift reference with a 72.5 mm step, 0.29 m/s nominal, trained on at std 0.15): share of 10 episodes of 25 s it stays up"
    command: evaluate analysis/policies/ferl_walk_fast_feasible --episodes 10
    value: [mean, survived_fraction]
    stated: 1.0
    interval: [0.722, 1.0]
    format: ".2f"
    commit: "c9f5028"
  - claim: walker
    what: "the same walker: mean forward speed [m/s]"
    command: evaluate analysis/policies/ferl_walk_fast_feasible --episodes 10
    value: [mean, mean_vx]
    stated: 0.271
    interval: [0.257, 0.285]
    commit: "c9f5028"
  - claim: walker
    what: "the same walker: mean sideways drift over 25 s [m] (at most 0.5)"
    command: evaluate analysis/policies/ferl_walk_fast_feasible --episodes 10
    value: [mean, lateral_drift]
    stated: 0.088
    interval: [0.0, 0.5]
    commit: "c9f5028"
