"""The reference alone (w = 0) on the stairs with or without the stairs plan, through
drake_ferl.evaluate's own episode loop (seeds SEED.., the same fall and top rules); prints one
JSON line per rise: reached the top of N, mean steps climbed, mean time to the fall.

    PYTHONPATH=. python analysis/stairs_reference/evaluate_plan.py [--gait G] [--plan
        [--speed-ratio R] [--set key=value ...] | --plan-file P.yaml]
        --rises 0.006 0.010 0.015 [--episodes 10] [--seed 7000]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
from pathlib import Path

import numpy as np

from drake_ferl.config import EnvConfig
from drake_ferl.config_io import with_overrides
from drake_ferl.evaluate import evaluate_episodes


def main() -> None:
    import sys

    sys.path.insert(0, str(Path(__file__).parent))
    from probe import scenario_from

    p = argparse.ArgumentParser()
    p.add_argument("--gait", type=Path)
    p.add_argument("--plan", action="store_true")
    p.add_argument("--plan-file", type=Path, help="a control.stairs_plan YAML (enables it)")
    p.add_argument("--speed-ratio", type=float, default=1.0)
    p.add_argument("--set", nargs="*")
    p.add_argument("--rises", type=float, nargs="+", default=[0.015])
    p.add_argument("--episodes", type=int, default=10)
    p.add_argument("--seed", type=int, default=7000)
    p.add_argument("--label", default="")
    args = p.parse_args()
    env = with_overrides(EnvConfig(), task="stairs")
    for rise in args.rises:
        args.rise = rise
        scenario = scenario_from(args)
        summary = evaluate_episodes(scenario, env, episodes=args.episodes, seed=args.seed)
        eps = summary["episodes"]
        falls = [e["survival_time"] for e in eps if e["fell"]]
        print(json.dumps({
            "label": args.label, "seed": args.seed, "rise_mm": round(1e3 * rise, 1),
            "reached_top": sum(e["reached_top"] for e in eps), "of": len(eps),
            "steps_climbed_mean": float(np.mean([e["steps_climbed"] for e in eps])),
            "falls": len(falls), "time_to_fall_mean": float(np.mean(falls)) if falls else None,
            "plan": dataclasses.asdict(scenario.control.stairs_plan)}), flush=True)


if __name__ == "__main__":
    main()
