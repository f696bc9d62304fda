"""How fast do the feasible exact-cycle references walk, against their plan? The step of
base.yaml lengthened (period 0.5 s, so 0.27 to 0.30 m/s nominal), each with the capture
step and roll lift of ../capture_step_roll_lift.yaml at a few roll-lift gains. For each:
the nominal checks of the feasibility pass (at 200 samples; ``walks_alone`` is measured here
instead), and the reference played alone (w = 0) for 25 s from seeds 0..N-1, with

- how many stay up;
- its speed over 1-4 s, after the start-up and before the heading has drifted far, as a
  fraction of the plan's (mean over the seeds still up at 4 s);
- its mean speed over the whole 25 s (those that stay up), which the heading's drift lowers.

    python analysis/gait_walk_0.3/exact_cycle/step_length/frontier.py [--seeds N]
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

import numpy as np

from drake_ferl.config import CaptureStepConfig, GaitConfig
from drake_ferl.config_io import load_config
from drake_ferl.feasibility import check_gait
from drake_ferl.walk_alone import reference_alone, walking_scenario

HERE = Path(__file__).resolve().parent
STEPS = (0.0675, 0.070, 0.0725, 0.075)  # m; base.yaml's is 0.0675
ROLL_LIFT_GAINS = (1.0, 1.5, 1.75)
SECONDS = 25.0
EARLY = (1.0, 4.0)  # s: the window of the early speed


def play(gait: GaitConfig, capture: CaptureStepConfig, seeds: range) -> list[dict[str, np.ndarray]]:
    """The reference alone from each seed: the trunk's time and x, up to a fall."""
    rollout = reference_alone(gait, walking_scenario(capture))
    traces = []
    for seed in seeds:
        rollout.reset(np.random.default_rng(seed))
        run = rollout.run(SECONDS, record=True, stop_on_fall=True)
        traces.append({"time": run.trace["time"], "x": run.trace["base_x"], "fell": run.fell})
    return traces


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seeds", type=int, default=10)
    args = parser.parse_args()
    base = load_config(GaitConfig, HERE.parent / "base.yaml")
    capture = load_config(CaptureStepConfig, HERE.parent / "capture_step_roll_lift.yaml")
    seeds = range(args.seeds)
    print(f"base.yaml, step lengthened; capture_step_roll_lift.yaml at each roll-lift gain; "
          f"alone {args.seeds} seeds x {SECONDS:g} s")
    print("  step (mm)  nominal (m/s)  nominal checks  gain  stay up  "
          f"speed {EARLY[0]:g}-{EARLY[1]:g} s (of plan)  25 s speed of those up")
    for step in STEPS:
        gait = dataclasses.replace(base, step_length=step)
        report = check_gait(gait, samples=200)
        verdict = "pass" if report.feasible else "fail: " + ",".join(report.failed)
        for gain in ROLL_LIFT_GAINS:
            traces = play(gait, dataclasses.replace(capture, roll_lift_gain=gain), seeds)
            early = [(np.interp(EARLY[1], t["time"], t["x"]) - np.interp(EARLY[0], t["time"], t["x"]))
                     / (EARLY[1] - EARLY[0]) for t in traces if t["time"][-1] >= EARLY[1]]
            whole = [t["x"][-1] / SECONDS for t in traces if not t["fell"]]
            early_text = (f"{np.mean(early):.3f} ({np.mean(early) / gait.nominal_speed:.2f})"
                          if early else "-")
            print(f"  {1000 * step:9.1f}  {gait.nominal_speed:13.3f}  {verdict:<14}  {gain:4.2f}  "
                  f"{len(whole):3d}/{len(traces):<3d}  {early_text:>22}  "
                  + (f"{np.mean(whole):.3f}" if whole else "-"), flush=True)


if __name__ == "__main__":
    main()
