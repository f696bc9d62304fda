"""Servo saturation of a run's checkpoints walking alone (issue 18): ``promote``'s
``servo_saturation`` (gait_quality's ``torque_saturated_fraction``, 10 s, noise off) on the
validation seeds 2000 and 2001, for the checkpoints named by their env steps; written as
JSON (null: the checkpoint fell before it could be measured).

Usage: python analysis/pushes/recovery_effort/checkpoint_saturation.py RUN_DIR OUT.json STEPS...
"""
import json
import sys
from pathlib import Path

from drake_ferl.promote import servo_saturation

SEEDS = (2000, 2001)

run, out, steps = Path(sys.argv[1]), Path(sys.argv[2]), [int(s) for s in sys.argv[3:]]
rows = []
for step in steps:
    row = {"env_steps": step}
    for seed in SEEDS:
        row[f"seed{seed}"] = servo_saturation(run, f"model_{step:09d}.zip", "walk", seed)
    print(row, flush=True)
    rows.append(row)
out.write_text(json.dumps({"run_dir": str(run), "seeds": SEEDS, "checkpoints": rows}, indent=1))
print(f"wrote {out}")
