"""How much does a tiny change of the actions change an episode, in Drake and in MuJoCo?

    python scripts/sim2sim_sensitivity.py RUN_DIR [--seconds 5] [--episodes 3] [--eps 1e-6]

Each episode runs three times per engine: with the policy's actions, and with every action
offset by +eps and by -eps (the same seed, so the same start). A robust walk moves by about
eps; a walk on the edge of falling moves by centimetres, or falls. The numbers tell whether
two engines' different outcomes mean different physics or just one marginal walk.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from pathlib import Path

from drake_ferl.evaluate import evaluate_episodes, policies_under_test
from drake_ferl.sim2sim import mujoco_episodes


def main(argv: list[str]) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("run_dir", type=Path)
    p.add_argument("--seconds", type=float, default=5.0)
    p.add_argument("--episodes", type=int, default=3)
    p.add_argument("--seed", type=int, default=1000)
    p.add_argument("--eps", type=float, default=1e-6)
    p.add_argument("--json", type=Path)
    args = p.parse_args(argv)
    (policy,) = policies_under_test([args.run_dir], reference_only=False)
    env = dataclasses.replace(policy.env, episode_seconds=args.seconds)
    rows = {}
    for engine, run in (("drake", evaluate_episodes), ("mujoco", mujoco_episodes)):
        runs = {}
        for offset in (0.0, args.eps, -args.eps):
            def act(obs, offset=offset):
                return policy.act(obs) + offset

            summary = run(policy.scenario, env, policy=act, include_phase=policy.include_phase,
                          episodes=args.episodes, seed=args.seed)
            runs[offset] = [(e["fell"], e["distance_x"]) for e in summary["episodes"]]
        base = runs[0.0]
        change = [max(abs(runs[o][i][1] - base[i][1]) for o in (args.eps, -args.eps))
                  for i in range(args.episodes)]
        flips = sum(runs[o][i][0] != base[i][0] for o in (args.eps, -args.eps)
                    for i in range(args.episodes))
        rows[engine] = {"runs": {repr(k): v for k, v in runs.items()},
                        "largest_distance_change_m": change, "fall_flips": flips}
        print(f"{engine:<7} largest change of the distance per episode [m]: "
              f"{' '.join(f'{c:.2e}' for c in change)}; fall or no fall flipped {flips} of "
              f"{2 * args.episodes} times")
    if args.json:
        args.json.write_text(json.dumps({"run_dir": str(args.run_dir), "eps": args.eps,
                                         "seconds": args.seconds, "engines": rows}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
