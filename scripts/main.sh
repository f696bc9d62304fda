#!/usr/bin/env bash
# The main job: set up .venv (reused when up to date), write the systems diagram, train the
# default FERL walker (w = 0.2, drake_ferl/configs/ferl_walk.yaml), pick its best checkpoint on
# validation seeds (promote: PPO's last update is not always its best), evaluate that over 10
# other seeds in the closed-loop Drake diagram, and write its HTML replay.
# Re-running it continues an interrupted training run and skips the finished steps.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/setup.sh"
cd "$root"
run="${RUN_DIR:-runs/ferl-walk-w0.2}"
py=.venv/bin/python
$py -m drake_ferl.diagram --out diagrams/
if [ -f "$run/state.json" ] && grep -q '"finished": true' "$run/state.json"; then
  echo "main: $run is already trained; evaluating it"
elif [ -f "$run/model.zip" ]; then
  $py -m drake_ferl.train --resume "$run"
else
  $py -m drake_ferl.train --config drake_ferl/configs/ferl_walk.yaml --run-dir "$run"
fi
if [ ! -f "$run/best/selection.json" ]; then
  $py -m drake_ferl.promote "$run" --out "$run/best" --force
fi
$py -m drake_ferl.evaluate "$run/best" --episodes 10 --json "$run/best/evaluation.json" \
  --html "$run/best/replay.html"
echo "open $run/best/replay.html in a browser to watch the walker (it works offline)"
