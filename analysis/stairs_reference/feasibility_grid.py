"""The grid that found configs/stairs_feasible_gait.yaml: the stairs reference (its gait and
plan) with the period, the double support and the plan's transfer changed, each cell checked
by ``python -m drake_ferl.feasibility --task stairs``; prints the verdict and the margins of
the checks that bind. Run from the repository root:

    python analysis/stairs_reference/feasibility_grid.py > analysis/stairs_reference/feasibility_grid.txt
"""

from __future__ import annotations

import itertools
import json
import subprocess
import sys
import tempfile
from pathlib import Path

import yaml

CONFIGS = Path("drake_ferl") / "configs"
BINDING = ("joint_rates", "balance", "footholds", "edge_clearance", "stairs_effort")


def margins(report: dict) -> dict:
    return {k: None if report[k]["worst_margin"] is None else round(report[k]["worst_margin"], 3)
            for k in BINDING}


def main() -> None:
    gait = yaml.safe_load((CONFIGS / "stairs_reference_gait.yaml").read_text())
    plan = yaml.safe_load((CONFIGS / "stairs_reference_plan.yaml").read_text())
    folder = Path(tempfile.mkdtemp())
    gait_file, plan_file, report_file = folder / "g.yaml", folder / "p.yaml", folder / "r.json"
    for period, double, transfer in itertools.product([1.1, 1.2, 1.3], [0.4, 0.45, 0.5],
                                                      [0.6, 0.75, 0.9]):
        gait_file.write_text(yaml.safe_dump(dict(gait, period=period, ramp_time=period,
                                                 double_support_ratio=double)))
        plan_file.write_text(yaml.safe_dump(dict(plan, transfer=transfer)))
        subprocess.run([sys.executable, "-m", "drake_ferl.feasibility", "--gait", str(gait_file),
                        "--task", "stairs", "--stairs-plan", str(plan_file), "--walk-seconds",
                        "0", "--json", str(report_file)], capture_output=True, check=False)
        report = json.loads(report_file.read_text())
        print(period, double, transfer, report["feasible"], margins(report), flush=True)


if __name__ == "__main__":
    main()
