"""How long a reference gait walks when Gaussian noise of a given std is added to the policy's
actions (zero mean), as PPO's initial policy does: a feasible gait with thin margins can walk
alone and still fall under the initial exploration, and then training starts from falls.

Usage: python scripts/walk_under_noise.py GAIT.yaml STD [--episodes N] [--seed S]
           [--correlation-time TAU]   (noise correlated in time, as ppo.noise_correlation_time)
       python scripts/walk_under_noise.py --screen DIR STD   (every walker of a gait_screen
       folder, fastest first, one JSON line each)
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import gzip
import json
from pathlib import Path

import numpy as np

from drake_ferl.config import GaitConfig, Scenario
from drake_ferl.config_io import load_config
from drake_ferl.env import KHR3HVEnv
from drake_ferl.rollout_workers import next_noise, noise_keep


def noisy_episodes(gait: GaitConfig, std: float, episodes: int, seed: int,
                   correlation_time: float = 0.0) -> list[tuple[float, bool]]:
    """(seconds walked, fell) of each episode, the env reset from seeds 100, 101, ..."""
    env = KHR3HVEnv(scenario=Scenario(gait=gait))
    rng = np.random.default_rng(seed)
    keep = noise_keep(correlation_time, env.control_period)
    size = env.action_space.shape[0]
    results = []
    for episode in range(episodes):
        env.reset(seed=100 + episode)
        steps, fell, noise = 0, False, None
        while True:
            noise = next_noise(rng, noise, size, keep)
            action = np.clip(std * noise, -1, 1)
            _, _, fell, truncated, _ = env.step(action.astype(np.float32))
            steps += 1
            if fell or truncated:
                break
        results.append((steps * env.control_period, bool(fell)))
    env.close()
    return results


def screen_walkers(folder: Path) -> list[tuple[int, float, GaitConfig]]:
    """(draw index, nominal speed, gait) of every walker of a ``gait_screen`` folder,
    fastest first (its walkers.json, with the parameters from screen.csv or screen.csv.gz)."""
    table = folder / "screen.csv"
    opened = open(table) if table.is_file() else gzip.open(folder / "screen.csv.gz", "rt")
    with opened as stream:
        rows = {int(r["index"]): r for r in csv.DictReader(stream)}
    names = [f.name for f in dataclasses.fields(GaitConfig)]
    walkers = json.loads((folder / "walkers.json").read_text())["walkers"]

    def value(text: str) -> int | float | str | None:  # the CSV's numbers, names and empties
        if text == "":
            return None
        for kind in (int, float):  # an integer field (zmp_corrections) stays an int
            try:
                return kind(text)
            except ValueError:
                pass
        return text

    return [(w["index"], w["nominal_speed"],
             GaitConfig(**{k: value(rows[w["index"]][k]) for k in names if k in rows[w["index"]]}))
            for w in sorted(walkers, key=lambda w: -w["nominal_speed"])]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("gait", help="a gait YAML, or with --screen a gait_screen folder")
    parser.add_argument("std", type=float)
    parser.add_argument("--screen", action="store_true", help="GAIT is a gait_screen folder")
    parser.add_argument("--episodes", type=int, default=4)
    parser.add_argument("--seed", type=int, default=0, help="noise seed; episodes from 100 + i")
    parser.add_argument("--correlation-time", type=float, default=0.0,
                        help="s; 0 (default): white noise")
    args = parser.parse_args()
    if args.std < 0 or args.episodes < 1 or args.correlation_time < 0:
        parser.error(f"std and --correlation-time must be >= 0 and episodes >= 1, got "
                     f"{args.std}, {args.correlation_time} and {args.episodes}")
    if args.screen:
        for index, speed, gait in screen_walkers(Path(args.gait)):
            results = noisy_episodes(gait, args.std, args.episodes, args.seed,
                                     args.correlation_time)
            print(json.dumps({"index": index, "nominal_speed": speed, "std": args.std,
                              "correlation_time": args.correlation_time,
                              "seconds": [s for s, _ in results],
                              "fell": [f for _, f in results]}), flush=True)
        return
    gait = load_config(GaitConfig, args.gait)
    results = noisy_episodes(gait, args.std, args.episodes, args.seed, args.correlation_time)
    for episode, (seconds, fell) in enumerate(results):
        print(f"std {args.std}, correlation time {args.correlation_time:g} s: episode "
              f"{episode} lasted {seconds:.1f} s, fell {fell}")


if __name__ == "__main__":
    main()
