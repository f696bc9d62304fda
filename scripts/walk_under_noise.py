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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("gait")
    parser.add_argument("std", type=float)
    parser.add_argument("--episodes", type=int, default=4)
    parser.add_argument("--seed", type=int, default=0, help="noise seed; episodes from 100 + i")
    args = parser.parse_args()
    if args.std < 0 or args.episodes < 1:
        parser.error(f"std must be >= 0 and episodes >= 1, got {args.std} and {args.episodes}")
    env = KHR3HVEnv(scenario=Scenario(gait=load_config(GaitConfig, args.gait)))
    rng = np.random.default_rng(args.seed)
    for episode in range(args.episodes):
        env.reset(seed=100 + episode)
        steps, fell = 0, False
        while True:
            action = np.clip(rng.normal(0.0, args.std, env.action_space.shape), -1, 1)
            _, _, fell, truncated, _ = env.step(action.astype(np.float32))
            steps += 1
            if fell or truncated:
                break
        print(f"std {args.std}: episode {episode} lasted {steps * env.control_period:.1f} s, "
              f"fell {fell}")


if __name__ == "__main__":
    main()
