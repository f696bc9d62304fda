"""Calibrate the stairs plan's trunk (speed_ratio, x_offset) on flat ground: the reference
alone from seeds 7000..7000+N-1, trunk x fitted as ratio * plan(t) + offset over
[2 ramp, SECONDS]; and the heel at each touchdown against the calibrated plan's prediction.

    PYTHONPATH=. python analysis/stairs_reference/calibrate.py [--gait G.yaml] [--seeds 4]
"""

from __future__ import annotations

import argparse
import dataclasses

import numpy as np

from drake_ferl.config import GaitConfig, Scenario, StairsPlanConfig
from drake_ferl.config_io import load_config, with_overrides
from drake_ferl.robot import load_robot
from drake_ferl.stairs_plan import StairsPlan
from drake_ferl.stairs_probe import probe_episode

SECONDS = 10.0


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--gait")
    p.add_argument("--seeds", type=int, default=4)
    args = p.parse_args()
    s = Scenario()
    if args.gait:
        s = dataclasses.replace(s, gait=load_config(GaitConfig, args.gait))
    s = dataclasses.replace(s, control=with_overrides(s.control, weight=0.0))
    plan0 = StairsPlan(s.gait, s.sim)
    ts, xs, runs = [], [], []
    for seed in range(7000, 7000 + args.seeds):
        r = probe_episode(s, seed, SECONDS)
        if r["fall"] is not None:
            print(f"seed {seed} fell on flat ground at {r['fall']['time']:.2f} s: left out")
            continue
        t, x = np.array(r["trunk"]["time"]), np.array(r["trunk"]["x"])
        sel = t > 2 * s.gait.ramp_time
        ts.append(t[sel])
        xs.append(x[sel])
        runs.append(r)
    t, x = np.concatenate(ts), np.concatenate(xs)
    ratio, offset = np.polyfit(plan0.trunk_x(t), x, 1)
    resid = x - (ratio * plan0.trunk_x(t) + offset)
    print(f"speed_ratio {ratio:.4f}  x_offset {offset:+.4f} m  trunk residual sd "
          f"{1e3 * resid.std():.1f} mm, max {1e3 * abs(resid).max():.1f} mm")
    plan = StairsPlan.from_config(s.gait, s.sim, StairsPlanConfig(
        enabled=True, speed_ratio=float(ratio), x_offset=float(offset)))
    leg = load_robot().legs["left"]
    rear = float(leg.p_F_sole_center[0] - 0.5 * leg.sole_size[0])
    errors = []
    for r in runs:
        for f in r["feet"].values():
            for td in f["touchdowns"]:
                if td["time"] < 2 * s.gait.ramp_time:
                    continue
                i = round(td["time"] / plan.half)
                if abs(td["time"] - i * plan.half) > 0.1:  # a re-contact, not a touchdown
                    continue
                errors.append(td["heel_x"] - (float(plan.natural_ankle_x(i * plan.half)) + rear))
    e = 1e3 * np.array(errors)
    print(f"heel at touchdown minus the calibrated plan's: mean {e.mean():+.1f} mm, sd "
          f"{e.std():.1f} mm, range {e.min():+.1f}..{e.max():+.1f} mm ({len(e)} touchdowns)")


if __name__ == "__main__":
    main()
