"""``python -m drake_ferl.push_ceiling``: 25 s survival under the paper's push schedule, against
the strongest push allowed.

Usage::

    python -m drake_ferl.push_ceiling [RUN_DIR ...] [--reference-only [--gait F]] --out DIR
        [--ceilings N ...] [--force-min N] [--episodes E] [--seed S]

The paper pushes the trunk once per gait cycle with 10-300 N along a random world axis. Here
every policy is evaluated (``evaluate``'s closed-loop episodes, the same seeds for every
policy and ceiling) with that schedule but with the force drawn from ``[force_min, ceiling]``
for each ceiling, so the result shows up to which push strength a controller survives the
whole 25 s, and where physics takes over (a 300 N, 5 ms push gives the 1.46 kg robot 1 m/s).

Output in DIR: ``<label>/ceiling_<N>.json`` per evaluation (written as each finishes, and
skipped when present, so an interrupted run continues), ``summary.json`` (survival with Wilson
95 % intervals and the mean survival time per policy and ceiling) and
``survival_vs_ceiling.png``.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from pathlib import Path

import numpy as np

from drake_ferl.cli import (
    TORQUE_SPEED_SERVO_HELP,
    UsageError,
    describe,
    run_main,
    write_json,
)
from drake_ferl.config import PerturbationConfig
from drake_ferl.config_io import ConfigError, with_overrides
from drake_ferl.evaluate import EvaluateConfig, evaluate_episodes, policies_under_test
from drake_ferl.figures import save_png
from drake_ferl.statistics import survival_summary

DEFAULT_CEILINGS = (25.0, 50.0, 100.0, 150.0, 200.0, 300.0)


@dataclasses.dataclass(frozen=True)
class CeilingConfig:
    ceilings: tuple[float, ...] = DEFAULT_CEILINGS  # N, the force range's upper ends
    force_min: float = PerturbationConfig.force_min  # N
    episodes: int = 20  # per policy and ceiling
    seed: int = EvaluateConfig.seed

    def __post_init__(self) -> None:
        if self.episodes < 1:
            raise ConfigError(f"--episodes must be >= 1, got {self.episodes}")
        if self.force_min < 0:
            raise ConfigError(f"--force-min must be >= 0 N, got {self.force_min}")
        if not self.ceilings:
            raise ConfigError("--ceilings needs at least one value")
        bad = [c for c in self.ceilings if c < self.force_min]
        if bad:
            raise ConfigError(f"--ceilings {bad[0]:g} is below --force-min {self.force_min:g}")


def summarize(results: dict[str, dict[float, dict]]) -> dict:
    out = {}
    for label, by_ceiling in results.items():
        rows = []
        for ceiling in sorted(by_ceiling):
            episodes = by_ceiling[ceiling]["episodes"]
            survived = sum(not e["fell"] for e in episodes)
            rows.append({"ceiling": ceiling, **survival_summary(survived, len(episodes)),
                         "mean_survival_time": float(np.mean([e["survival_time"]
                                                              for e in episodes])),
                         "mean_vx": float(np.mean([e["mean_vx"] for e in episodes]))})
        out[label] = rows
    return out


def plot(summary: dict, force_min: float):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax_p, ax_t) = plt.subplots(1, 2, figsize=(11, 4.2))
    for label, rows in summary.items():
        x = np.array([r["ceiling"] for r in rows])
        p = np.array([r["p"] for r in rows])
        lo = np.array([r["ci95"][0] for r in rows])
        hi = np.array([r["ci95"][1] for r in rows])
        ax_p.errorbar(x, p, yerr=[p - lo, hi - p], marker="o", capsize=3, label=label)
        ax_t.plot(x, [r["mean_survival_time"] for r in rows], marker="o", label=label)
    ax_p.set_ylabel("survived the whole 25 s (Wilson 95 %)")
    ax_t.set_ylabel("mean survival time [s]")
    for ax in (ax_p, ax_t):
        ax.set_xlabel(f"push ceiling [N] (force uniform in [{force_min:g}, ceiling], one push "
                      "per gait cycle)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    ax_p.set_ylim(-0.03, 1.03)
    fig.tight_layout()
    return fig


def _run(args: argparse.Namespace) -> int:
    settings = CeilingConfig(**{k: v for k, v in (
        ("ceilings", tuple(args.ceilings) if args.ceilings else None),
        ("force_min", args.force_min), ("episodes", args.episodes), ("seed", args.seed))
        if v is not None})
    policies = policies_under_test(args.run_dirs, reference_only=args.reference_only,
                                   gait=args.gait, torque_speed_servo=args.torque_speed_servo)
    results: dict[str, dict[float, dict]] = {}
    for under_test in policies:
        label, scenario, base_env = under_test.label, under_test.scenario, under_test.env
        results[label] = {}
        for ceiling in settings.ceilings:
            path = args.out / label / f"ceiling_{ceiling:g}.json"
            if path.is_file():
                stored = json.loads(path.read_text())
                same = (stored["settings"]["episodes"] == settings.episodes
                        and stored["settings"]["seed"] == settings.seed
                        and stored["settings"]["perturbation"]["force_min"] == settings.force_min)
                if not same:
                    raise UsageError(f"{path} was made with other --episodes, --seed or "
                                     "--force-min; use another --out")
                results[label][ceiling] = stored
                continue
            perturbation = with_overrides(base_env.perturbation, enabled=True,
                                          force_min=settings.force_min, force_max=ceiling)
            env = dataclasses.replace(base_env, perturbation=perturbation)
            summary = evaluate_episodes(
                scenario, env, policy=under_test.act, include_phase=under_test.include_phase,
                episodes=settings.episodes, seed=settings.seed)
            write_json(path, summary)
            results[label][ceiling] = summary
            mean = summary["mean"]
            print(f"{label:<28} ceiling {ceiling:>5g} N: survived {mean['survived_fraction']:.0%}"
                  f" of {settings.episodes}, mean survival {mean['survival_time']:.1f} s")
    table = summarize(results)
    write_json(args.out / "summary.json", {"settings": dataclasses.asdict(settings),
                                           "policies": table})
    save_png(plot(table, settings.force_min), args.out / "survival_vs_ceiling.png")
    print(f"wrote {args.out}/summary.json and survival_vs_ceiling.png")
    return 0


def _parser() -> argparse.ArgumentParser:
    d = CeilingConfig()
    p = argparse.ArgumentParser(prog="python -m drake_ferl.push_ceiling",
                                description=describe(__doc__))
    p.add_argument("run_dirs", type=Path, nargs="*", metavar="RUN_DIR")
    p.add_argument("--reference-only", action="store_true", help="also the reference alone (w = 0)")
    p.add_argument("--gait", type=Path, metavar="FILE.yaml", help="with --reference-only: the gait")
    p.add_argument("--torque-speed-servo", action="store_true", help=TORQUE_SPEED_SERVO_HELP)
    p.add_argument("--ceilings", type=float, nargs="+", metavar="N",
                   help=f"push force ceilings [N] (default {' '.join(f'{c:g}' for c in d.ceilings)})")
    p.add_argument("--force-min", type=float, help=f"default {d.force_min:g} N")
    p.add_argument("--episodes", type=int, help=f"per policy and ceiling (default {d.episodes})")
    p.add_argument("--seed", type=int, help=f"seed of the first episode (default {d.seed})")
    p.add_argument("--out", type=Path, required=True)
    return p


def main(argv: list[str] | None = None) -> int:
    return run_main(_run, _parser(), argv)


if __name__ == "__main__":
    sys.exit(main())
