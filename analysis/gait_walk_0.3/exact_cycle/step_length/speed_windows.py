"""Where a walker's 25 s mean speed comes from: the trunk's forward speed over 1-4 s, 4-10 s
and 10-25 s, and its sideways position at the end, for a policy folder and for its reference
alone (w = 0), from the given seeds. A walk that turns loses forward speed late; a policy
that lengthens the stride walks faster than its reference early.

    python analysis/gait_walk_0.3/exact_cycle/step_length/speed_windows.py FOLDER [--seeds 1000 1001]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from drake_ferl.diagram import build_closed_loop
from drake_ferl.policy_io import load_policy
from drake_ferl.rollout import Rollout

SECONDS = 25.0
WINDOWS = ((1.0, 4.0), (4.0, 10.0), (10.0, 25.0))  # s


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("folder", type=Path)
    parser.add_argument("--seeds", type=int, nargs="+", default=[1000, 1001])
    args = parser.parse_args()
    loaded = load_policy(args.folder)
    print(f"{args.folder}: forward speed (m/s) by window; seeds {args.seeds}")
    print("  controller  seed  " + "  ".join(f"{a:g}-{b:g} s" for a, b in WINDOWS)
          + "  25 s mean  y at the end (m)")
    for label, policy in (("FERL", loaded.act), ("reference", None)):
        rollout = Rollout(build_closed_loop(loaded.scenario, policy,
                                            include_phase=loaded.include_phase,
                                            include_pusher=False))
        for seed in args.seeds:
            rollout.reset(np.random.default_rng(seed))
            run = rollout.run(SECONDS, record=True, stop_on_fall=True)
            t, x = run.trace["time"], run.trace["base_x"]
            if run.fell:
                print(f"  {label:<10}  {seed}  fell at {run.fall_time:.2f} s")
                continue
            speeds = [(np.interp(b, t, x) - np.interp(a, t, x)) / (b - a) for a, b in WINDOWS]
            print(f"  {label:<10}  {seed}  " + "  ".join(f"{v:7.3f}" for v in speeds)
                  + f"  {x[-1] / SECONDS:9.3f}  {run.trace['base_y'][-1]:+.2f}", flush=True)


if __name__ == "__main__":
    main()
