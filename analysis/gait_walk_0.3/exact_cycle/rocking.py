"""How a reference played alone (w = 0, seed 0) tracks its joints and rocks its trunk: the
walk's speed (a line through x after 3 s), each left-leg joint's range in the reference and in
the simulation, its error to the command, and the trunk's pitch and roll (mean, range).

    python analysis/gait_walk_0.3/exact_cycle/rocking.py GAIT.yaml [--capture-step FILE.yaml]
        [--seconds S]
"""

from __future__ import annotations

import argparse
import logging
from pathlib import Path

import numpy as np

from drake_ferl.config import CaptureStepConfig, GaitConfig
from drake_ferl.config_io import load_config
from drake_ferl.walk_alone import reference_alone, walking_scenario

JOINTS = ("left_thigh_pitch", "left_knee_pitch", "left_ankle_pitch", "left_hip_roll",
          "left_foot_roll")


def main() -> None:
    logging.getLogger("drake").addFilter(lambda r: "stationary condition" not in r.getMessage())
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("gait", type=Path)
    parser.add_argument("--capture-step", type=Path, help="control.capture_step fields")
    parser.add_argument("--seconds", type=float, default=8.0)
    args = parser.parse_args()
    capture = load_config(CaptureStepConfig, args.capture_step) if args.capture_step else None
    rollout = reference_alone(load_config(GaitConfig, args.gait), walking_scenario(capture))
    rollout.reset(np.random.default_rng(0))
    run = rollout.run(args.seconds, record=True, stop_on_fall=True)
    trace, t = run.trace, run.trace["time"]
    late = t > 3.0
    print(f"{args.gait}{' with ' + str(args.capture_step) if args.capture_step else ''}: "
          + (f"fell at {run.fall_time:.2f} s" if run.fell else f"up {args.seconds:g} s")
          + (f", {np.polyfit(t[late], trace['base_x'][late], 1)[0]:.3f} m/s after 3 s"
             if late.sum() > 10 else ""))
    for joint in JOINTS:
        q, ref, cmd = (trace[f"{k}_{joint}"][late] for k in ("q", "ref", "cmd"))
        print(f"  {joint:18s} range: reference {np.ptp(ref):.3f}, simulated {np.ptp(q):.3f} rad; "
              f"error to the command: mean {np.mean(q - cmd):+.3f}, rms "
              f"{np.sqrt(np.mean((q - cmd) ** 2)):.3f} rad")
    qw, qx, qy, qz = (trace[k][late] for k in ("base_qw", "base_qx", "base_qy", "base_qz"))
    pitch = np.degrees(np.arcsin(np.clip(2 * (qw * qy - qz * qx), -1, 1)))
    roll = np.degrees(np.arctan2(2 * (qw * qx + qy * qz), 1 - 2 * (qx * qx + qy * qy)))
    print(f"  trunk pitch {pitch.mean():+.2f} deg (range {np.ptp(pitch):.2f}), roll "
          f"{roll.mean():+.2f} deg (range {np.ptp(roll):.2f})")


if __name__ == "__main__":
    main()
