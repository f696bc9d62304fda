"""How long a reference gait walks when Gaussian noise of a given std is added to the policy's
actions (zero mean), as PPO's initial policy does: a feasible gait with thin margins can walk
alone and still fall under the initial exploration, and then training starts from falls.

Usage: python scripts/walk_under_noise.py GAIT.yaml STD [--episodes N] [--seed S]
"""

from __future__ import annotations

import argparse

import numpy as np

from drake_ferl.config import GaitConfig, Scenario
from drake_ferl.config_io import load_config
from drake_ferl.env import KHR3HVEnv


def noisy_episodes(gait: GaitConfig, std: float, episodes: int, seed: int
                   ) -> list[tuple[float, bool]]:
    """(seconds walked, fell) of each episode, the env reset from seeds 100, 101, ..."""
    env = KHR3HVEnv(scenario=Scenario(gait=gait))
    rng = np.random.default_rng(seed)
    results = []
    for episode in range(episodes):
        env.reset(seed=100 + episode)
        steps, fell = 0, False
        while True:
            action = np.clip(rng.normal(0.0, std, env.action_space.shape), -1, 1)
            _, _, fell, truncated, _ = env.step(action.astype(np.float32))
            steps += 1
            if fell or truncated:
                break
        results.append((steps * env.control_period, bool(fell)))
    env.close()
    return results


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("gait")
    parser.add_argument("std", type=float)
    parser.add_argument("--episodes", type=int, default=4)
    parser.add_argument("--seed", type=int, default=0, help="noise seed; episodes from 100 + i")
    args = parser.parse_args()
    if args.std < 0 or args.episodes < 1:
        parser.error(f"std must be >= 0 and episodes >= 1, got {args.std} and {args.episodes}")
    gait = load_config(GaitConfig, args.gait)
    for episode, (seconds, fell) in enumerate(noisy_episodes(gait, args.std, args.episodes,
                                                              args.seed)):
        print(f"std {args.std}: episode {episode} lasted {seconds:.1f} s, fell {fell}")


if __name__ == "__main__":
    main()
