"""The roll lift (``control.capture_step.roll_lift_gain`` / ``roll_lift_hold``) on the
exact-cycle gait with the capture step: each setting played alone (w = 0) for 25 s from
seeds 0-19, the walking check's rollouts (``walk_alone.rollout_reference``). Prints, per
setting, how many stay up, the mean distance of all 20 (a fall's counts to the fall) and
the mean speed of those that stay up (distance / 25 s).

    python analysis/gait_walk_0.3/exact_cycle/roll_lift/grid.py [--seconds S] [--seeds N]
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

import numpy as np

from drake_ferl.config import CaptureStepConfig, GaitConfig
from drake_ferl.config_io import load_config
from drake_ferl.walk_alone import rollout_reference, walking_scenario

HERE = Path(__file__).resolve().parent
SETTINGS = [(0.0, 0.15), (1.0, 0.15), (1.25, 0.15), (1.5, 0.15), (2.0, 0.15),
            (1.5, 0.05), (1.5, 0.1), (1.5, 0.2), (1.5, 0.25)]  # (gain, hold s)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seconds", type=float, default=25.0)
    parser.add_argument("--seeds", type=int, default=20)
    args = parser.parse_args()
    gait = load_config(GaitConfig, HERE.parent / "base.yaml")
    capture = load_config(CaptureStepConfig, HERE.parent / "capture_step.yaml")
    seeds = range(args.seeds)
    print(f"base.yaml with capture_step.yaml and the roll lift; {args.seeds} seeds x "
          f"{args.seconds:g} s alone")
    print("  gain  hold (s)  stay up  mean distance (m)  speed of those up (m/s)")
    for gain, hold in SETTINGS:
        setting = dataclasses.replace(capture, roll_lift_gain=gain, roll_lift_hold=hold)
        runs = rollout_reference(gait, args.seconds, seeds, walking_scenario(setting))
        up = [r.distance_x / args.seconds for r in runs if not r.fell]
        print(f"  {gain:4.2f}  {hold:8.2f}  {len(up):3d}/{len(runs)}  "
              f"{np.mean([r.distance_x for r in runs]):17.2f}  "
              + (f"{np.mean(up):.3f}" if up else "-"), flush=True)


if __name__ == "__main__":
    main()
