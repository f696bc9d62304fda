#!/usr/bin/env bash
# The REPORT's Drake-beside-MuJoCo table again at MuJoCo's converged step (0.05 ms, sim2sim's
# default since 2026-12-24; analysis/sim2sim/step_convergence/): seeds 1000-1009, 25 s.
# Usage (from the repository root): bash analysis/sim2sim/at_0.05ms.sh flat|pushes|fast|exact
# "exact" needs the two references alone, made by
#   python scripts/policy_variant.py analysis/policies/ferl_walk_roll_lift \
#       runs/variants/step67.5_reference_alone scenario.control.weight=0
#   python scripts/policy_variant.py analysis/policies/ferl_walk_fast_feasible_v1 \
#       runs/variants/step72.5_reference_alone scenario.control.weight=0
set -euo pipefail
out=analysis/sim2sim/at_0.05ms
python=${PYTHON:-python}
mkdir -p "$out"
p=analysis/policies
shipped=("$p/ferl_walk_w0.2" "$p/ferl_walk_push_w0.2" "$p/ferl_w0.2" "$p/plain_rl"
         "$p/ferl_walk_randomized" "$p/ferl_push_recovery")
for part in "$@"; do
  case "$part" in
    flat) "$python" -m drake_ferl.sim2sim "${shipped[@]}" --reference-only --episodes 10 \
            --json "$out/flat_10_seeds.json" ;;
    pushes) "$python" -m drake_ferl.sim2sim "${shipped[@]}" --reference-only --episodes 10 \
              --force-range 10 50 --json "$out/pushes_50N_10_seeds.json" ;;
    fast) "$python" -m drake_ferl.sim2sim --reference-only --gait drake_ferl/configs/gait_fast.yaml \
            --episodes 10 --json "$out/fast_gait_reference_10_seeds.json" ;;
    exact) "$python" -m drake_ferl.sim2sim "$p/ferl_walk_feasible" "$p/ferl_walk_roll_lift" \
             "$p/ferl_walk_fast_feasible_v1" runs/variants/step67.5_reference_alone \
             runs/variants/step72.5_reference_alone --episodes 10 \
             --json "$out/exact_cycle_10_seeds.json" ;;
    *) echo "unknown part $part (flat, pushes, fast, exact)" >&2; exit 2 ;;
  esac
done
