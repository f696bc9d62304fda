#!/usr/bin/env bash
# Issue 18's push-recovery targets for one policy folder, on seeds that no training or
# selection uses (training: its own seed; promote's validation: 2000 up):
#   single pushes forward/backward 10-175 N and sideways 10-100 N (100 trials each, seed 8000),
#   the paper's schedule up to 100 N (20 x 25 s, seeds 1000-1019), flat ground (10 x 25 s,
#   seeds 1000-1009) and gait_quality (10 s, seed 1000).
# Usage: bash scripts/push_recovery_targets.sh POLICY_FOLDER OUT_DIR [--torque-speed-servo]
# Each result is written by its own command into OUT_DIR; the commands are echoed first.
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: bash scripts/push_recovery_targets.sh POLICY_FOLDER OUT_DIR [--torque-speed-servo]" >&2
  exit 2
fi
policy=$1 out=$2; shift 2
python=${PYTHON:-python}
mkdir -p "$out"
run() { echo "+ $*"; "$@"; }
run "$python" -m drake_ferl.montecarlo "$policy" --trials 100 --seed 8000 --force-range 10 175 \
  --directions x+ x- --horizon 5 --out "$out/forward_backward" "$@"
run "$python" -m drake_ferl.montecarlo "$policy" --trials 100 --seed 8000 --force-range 10 100 \
  --directions y+ y- --horizon 5 --out "$out/sideways" "$@"
run "$python" -m drake_ferl.push_ceiling "$policy" --ceilings 100 --episodes 20 \
  --out "$out/ceiling_100" "$@"
run "$python" -m drake_ferl.evaluate "$policy" --episodes 10 --json "$out/flat.json" "$@"
run "$python" -m drake_ferl.gait_quality "$policy" --out "$out/gait_quality" --html-seconds 0 "$@"
