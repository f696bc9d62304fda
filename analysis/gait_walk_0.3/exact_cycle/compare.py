"""The ZMP plan's repeated cycle, ten harmonics against the exact periodic solution
(``gait.zmp_cycle``), on gaits with no double support, each judged by the feasibility pass
(200 samples per cycle, no walking check).

    python analysis/gait_walk_0.3/exact_cycle/compare.py [SPEED ...]

The gaits: ../joint_swing/base.yaml with crouch 0.205 m, lift 12 mm, no double support, the
Hermite swing or the cruise swing (ramp 0.15), periods 0.5 and 0.56 s, 0 or 2 multibody
corrections (``gait.zmp_corrections``).
"""

from __future__ import annotations

import dataclasses
import itertools
import logging
import sys
from pathlib import Path

from drake_ferl.config import GaitConfig
from drake_ferl.config_io import load_config
from drake_ferl.feasibility import check_gait
from drake_ferl.robot import load_robot
from drake_ferl.whole_body import whole_body_model

BASE = Path(__file__).resolve().parents[1] / "joint_swing" / "base.yaml"


def main() -> None:
    # ZmpPlanner warns of every plan's end (the plan's tail cycles, which are not used)
    logging.getLogger("drake").addFilter(lambda r: "stationary condition" not in r.getMessage())
    speeds = [float(v) for v in sys.argv[1:]] or [0.24, 0.27, 0.3]
    robot = load_robot()
    model = whole_body_model(robot.sdf_path)
    base = load_config(GaitConfig, BASE)
    print("speed m/s | swing ramp | cycle | corrections | period s | balance mm (samples "
          "outside) | rate margin rad/s | failing")
    for speed, ramp, cycle, corrections, period in itertools.product(
            speeds, (None, 0.15), ("harmonics", "exact"), (0, 2), (0.5, 0.56)):
        gait = dataclasses.replace(base, stance_height=0.205, period=period, ramp_time=period,
                                   step_length=0.5 * speed * period, double_support_ratio=0.0,
                                   step_height=0.012, swing_ramp=ramp, zmp_cycle=cycle,
                                   zmp_corrections=corrections)
        report = check_gait(gait, robot, 200, model=model)
        balance, rates = report.checks["balance"], report.checks["joint_rates"]
        print(f"{speed} | {ramp} | {cycle} | {corrections} | {period} | "
              f"{balance.worst_margin:+.1f} ({balance.extra['outside_samples']}) | "
              f"{rates.worst_margin:+.2f} | {', '.join(report.failed) or '-'}", flush=True)


if __name__ == "__main__":
    main()
