"""A grid over crouch, period, double support and lift at one nominal speed, with the joint-space
swing (``gait.swing_space: joint``), every gait judged by the feasibility pass (120 samples per
cycle, no walking check); prints the ten with the best joint-rate margin and what they fail.

    python analysis/gait_walk_0.3/joint_swing/grid.py SPEED [SWING_RAMP] [--crouch M ...]
        [--period S ...] [--double-support R ...] [--lift M ...] [--zmp-corrections N] [--all]

Each option replaces that axis of the grid (the defaults below); ``--all`` prints every gait
checked instead of the ten best.

The other parameters come from ``base.yaml`` beside this file (the ZMP-plan gait of
../cruise_swing/max_speed/zmp_cubic/best.yaml with the joint swing).
"""

from __future__ import annotations

import argparse
import dataclasses
import itertools
import logging
from pathlib import Path

from drake_ferl.config import GaitConfig
from drake_ferl.config_io import load_config
from drake_ferl.feasibility import check_gait
from drake_ferl.robot import load_robot
from drake_ferl.whole_body import whole_body_model

CROUCH = (0.195, 0.2, 0.205, 0.21, 0.215)  # m, stance_height
PERIOD = (0.44, 0.5, 0.56, 0.62, 0.7)  # s
DOUBLE_SUPPORT = (0.0, 0.05, 0.1, 0.15, 0.2)
LIFT = (0.012, 0.015)  # m, step_height


def _arguments() -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("speed", type=float, help="nominal speed, m/s")
    parser.add_argument("swing_ramp", type=float, nargs="?", default=None,
                        help="gait.swing_ramp (default: the Hermite)")
    parser.add_argument("--crouch", type=float, nargs="+", default=CROUCH)
    parser.add_argument("--period", type=float, nargs="+", default=PERIOD)
    parser.add_argument("--double-support", type=float, nargs="+", default=DOUBLE_SUPPORT)
    parser.add_argument("--lift", type=float, nargs="+", default=LIFT)
    parser.add_argument("--zmp-corrections", type=int, default=0,
                        help="gait.zmp_corrections: multibody corrections of the ZMP plan")
    parser.add_argument("--all", action="store_true", help="print every gait checked")
    return parser.parse_args()


def main() -> None:
    # ZmpPlanner warns of every plan's end (the plan's tail cycles, which are not used)
    logging.getLogger("drake").addFilter(lambda r: "stationary condition" not in r.getMessage())
    args = _arguments()
    speed, ramp = args.speed, args.swing_ramp
    robot = load_robot()
    model = whole_body_model(robot.sdf_path)
    base = dataclasses.replace(load_config(GaitConfig, Path(__file__).with_name("base.yaml")),
                               swing_ramp=ramp, zmp_corrections=args.zmp_corrections)
    rows, unreachable = [], 0
    for crouch, period, dsr, lift in itertools.product(args.crouch, args.period,
                                                       args.double_support, args.lift):
        gait = dataclasses.replace(base, stance_height=crouch, period=period, ramp_time=period,
                                   step_length=0.5 * speed * period, double_support_ratio=dsr,
                                   step_height=lift)
        try:
            report = check_gait(gait, robot, 120, model=model)
        except ValueError:  # the ZMP plan cannot pose legs out of reach
            unreachable += 1
            continue
        rates = report.checks["joint_rates"].worst_margin
        failing = [name for name, check in report.checks.items() if not check.feasible]
        rows.append((-99.0 if rates is None else rates, crouch, period, dsr, lift, failing,
                     report.checks["balance"].worst_margin,
                     report.checks["joint_rates"].extra.get("worst_joint", "-")))
    rows.sort(key=lambda row: -row[0])
    print(f"{speed} m/s, swing_ramp {ramp}, zmp_corrections {args.zmp_corrections}: "
          f"{len(rows)} gaits checked, {unreachable} out of reach, "
          f"{sum(not row[5] for row in rows)} feasible")
    for rates, crouch, period, dsr, lift, failing, balance, joint in rows[:None if args.all else 10]:
        print(f"  rate margin {rates:+.2f} rad/s ({joint}), balance {balance:+.1f} mm: crouch "
              f"{crouch} period {period} double support {dsr} lift {lift}; fails "
              f"{', '.join(failing) or '-'}")


if __name__ == "__main__":
    main()
