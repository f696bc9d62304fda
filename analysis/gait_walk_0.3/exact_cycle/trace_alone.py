"""The trunk of a reference played alone (w = 0) from one seed: roll, pitch, position and
forward velocity every 0.04 s until it falls, for the README's account of how base.yaml falls.

    python analysis/gait_walk_0.3/exact_cycle/trace_alone.py [GAIT.yaml] [--seed S] [--seconds T]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from drake_ferl.config import GaitConfig
from drake_ferl.config_io import load_config
from drake_ferl.walk_alone import reference_alone


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("gait", type=Path, nargs="?", default=Path(__file__).with_name("base.yaml"))
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--seconds", type=float, default=4.0)
    args = parser.parse_args()
    rollout = reference_alone(load_config(GaitConfig, args.gait))
    rollout.reset(np.random.default_rng(args.seed))
    trace = rollout.run(args.seconds, record=True, stop_on_fall=True).trace
    qw, qx, qy, qz = (trace[k] for k in ("base_qw", "base_qx", "base_qy", "base_qz"))
    roll = np.degrees(np.arctan2(2 * (qw * qx + qy * qz), 1 - 2 * (qx * qx + qy * qy)))
    pitch = np.degrees(np.arcsin(np.clip(2 * (qw * qy - qz * qx), -1, 1)))
    t = trace["time"]
    for i in range(0, len(t), max(1, round(0.04 / (t[1] - t[0])))):
        print(f"t {t[i]:.2f} s  roll {roll[i]:+6.1f}  pitch {pitch[i]:+6.1f} deg  x "
              f"{trace['base_x'][i]:+.3f}  y {trace['base_y'][i]:+.3f} m  vx {trace['base_vx'][i]:+.3f} m/s")


if __name__ == "__main__":
    main()
