#!/usr/bin/env bash
# Set up .venv (reused when up to date), write the systems diagram, and play the reference
# gait for 10 s with a Meshcat HTML replay, a per-step trace and a JSON summary.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/setup.sh"
cd "$root"
out="${OUT:-runs/reference}"
.venv/bin/python -m drake_ferl.diagram --out diagrams/
.venv/bin/python -m drake_ferl.play --weight 0 --seconds 10 \
  --html "$out/replay.html" --trace "$out/trace.csv" --json "$out/summary.json"
echo "open $out/replay.html in a browser to watch the gait (it works offline)"
