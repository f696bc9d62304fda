"""Throwaway-sized measurement (issue 18): would a trunk that bobs at twice the gait's
frequency lower the joint rates of a 0.3 m/s gait? The gait code has no such option; this
script adds one to ``SinusoidalGait._paths`` for its own run only: both ankle targets move by
-A cos(2 pi (t - t_mid) / (period / 2)) in z (trunk frame), so the trunk is A higher at each
mid single support (t_mid) and A lower at each mid double support; the feet's world paths are
unchanged. It prints the 15 gaits of the best joint-rate margin over a grid (crouch
0.19-0.205 m, period 0.6-0.8 s, double support 0-0.1, lift 12 mm, the joint swing of
base.yaml), judged by the feasibility pass (120 samples per cycle, no walking check).

    python analysis/gait_walk_0.3/joint_swing/trunk_bob.py SPEED SWING_RAMP|- A[,A...]
"""

from __future__ import annotations

import dataclasses
import itertools
import logging
import sys
from pathlib import Path

import numpy as np

from drake_ferl import gait as gait_module
from drake_ferl.config import GaitConfig
from drake_ferl.config_io import load_config
from drake_ferl.feasibility import check_gait
from drake_ferl.robot import load_robot
from drake_ferl.whole_body import whole_body_model

CROUCH = (0.19, 0.195, 0.2, 0.205)  # m
PERIOD = (0.6, 0.7, 0.8)  # s
DOUBLE_SUPPORT = (0.0, 0.05, 0.1)
AMPLITUDE = [0.0]  # m, set per grid point below
_paper_paths = gait_module.SinusoidalGait._paths


def _bobbing_paths(self, t, shift):
    paths = _paper_paths(self, t, shift)
    c = self.config
    half = 0.5 * c.period
    mid_single = 0.5 * (c.double_support_time + half)
    bob = AMPLITUDE[0] * self.envelope(t) * np.cos(2.0 * np.pi * (np.asarray(t) - mid_single)
                                                    / half)
    paths.left[:, 2] -= bob
    paths.right[:, 2] -= bob
    return paths


def main() -> None:
    logging.getLogger("drake").addFilter(lambda r: "stationary condition" not in r.getMessage())
    gait_module.SinusoidalGait._paths = _bobbing_paths
    speed = float(sys.argv[1])
    ramp = None if sys.argv[2] == "-" else float(sys.argv[2])
    amplitudes = [float(a) for a in sys.argv[3].split(",")]
    robot = load_robot()
    model = whole_body_model(robot.sdf_path)
    base = load_config(GaitConfig, Path(__file__).with_name("base.yaml"))
    rows, unreachable = [], 0
    for amplitude, crouch, period, dsr in itertools.product(amplitudes, CROUCH, PERIOD,
                                                            DOUBLE_SUPPORT):
        AMPLITUDE[0] = amplitude
        gait = dataclasses.replace(base, stance_height=crouch, period=period, ramp_time=period,
                                   step_length=0.5 * speed * period, double_support_ratio=dsr,
                                   step_height=0.012, swing_ramp=ramp)
        try:
            checks = check_gait(gait, robot, 120, model=model).checks
        except ValueError:  # out of reach
            unreachable += 1
            continue
        rates = checks["joint_rates"]
        rows.append((rates.worst_margin if rates.worst_margin is not None else -99.0, amplitude,
                     crouch, period, dsr, rates.extra.get("worst_joint", "-"),
                     checks["balance"].worst_margin,
                     [name for name, check in checks.items() if not check.feasible]))
    rows.sort(key=lambda row: -row[0])
    print(f"{speed} m/s, swing_ramp {ramp}, bob {amplitudes} m: {len(rows)} checked, "
          f"{unreachable} out of reach")
    for rates, amplitude, crouch, period, dsr, joint, balance, failing in rows[:15]:
        print(f"  rate margin {rates:+.2f} rad/s ({joint}), balance {balance:+.1f} mm: bob "
              f"{amplitude} crouch {crouch} period {period} double support {dsr}; fails "
              f"{', '.join(failing) or '-'}")


if __name__ == "__main__":
    main()
