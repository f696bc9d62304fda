#!/usr/bin/env bash
# MuJoCo's step against the outcome: the same policies and references at 1, 0.5, 0.25, 0.1 and
# 0.05 ms (--substeps 5 ... 100 per 5 ms plant step), seeds 1000-1004, 25 s.
# Usage: bash analysis/sim2sim/step_convergence/sweep.sh N [N ...]   (from the repository root)
# Needs runs/variants/step72.5_reference_alone, made by
#   python scripts/policy_variant.py analysis/policies/ferl_walk_fast_feasible_v1 \
#       runs/variants/step72.5_reference_alone scenario.control.weight=0
set -euo pipefail
out=analysis/sim2sim/step_convergence
python=${PYTHON:-python}
for n in "$@"; do
  "$python" -m drake_ferl.sim2sim analysis/policies/ferl_w0.2 analysis/policies/ferl_walk_w0.2 \
      analysis/policies/ferl_walk_fast_feasible_v1 runs/variants/step72.5_reference_alone \
      --reference-only --episodes 5 --substeps "$n" --json "$out/policies_substeps_$n.json"
  "$python" -m drake_ferl.sim2sim --reference-only --gait drake_ferl/configs/gait_fast.yaml \
      --episodes 5 --substeps "$n" --json "$out/fast_gait_substeps_$n.json"
done
