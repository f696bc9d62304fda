"""``python -m drake_ferl.curves``: learning curves of run folders (the paper's Figure 6), and
the paper's efficiency measure: paper-equivalent steps to 95 % of the maximum reward.

The x axis is paper-equivalent steps (simulated seconds / 5 ms), so runs with different
control periods compare on simulated experience, as the paper's "steps" are 5 ms physics
steps. The reward curve is the mean training-episode reward per PPO update (exploration
noise on), smoothed over ``window`` updates before the 95 % point is read off.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
from pathlib import Path

import numpy as np

from drake_ferl.cli import UsageError, describe, run_main, write_json
from drake_ferl.figures import save_png
from drake_ferl.runs import PROGRESS_FILE

# --metric: the progress.csv column each curve shows, and its axis label. Rewards of runs with
# different reward variants do not compare; episode length and speed do.
METRICS = {
    "reward": ("mean_episode_reward", "mean training-episode reward"),
    "episode_seconds": ("mean_episode_seconds", "mean training-episode length [s]"),
    "full_length": ("full_length_fraction", "training episodes lasting the whole 25 s"),
    "forward_speed": ("mean_forward_speed", "mean training-episode forward speed [m/s]"),
    "reached_goal": ("reached_goal_fraction", "training episodes reaching the stairs' top"),
    "stairs_rise": ("stairs_rise", "step height trained on [m] (the riser curriculum)"),
}


@dataclasses.dataclass(frozen=True)
class Curve:
    label: str
    paper_steps: np.ndarray
    wall_seconds: np.ndarray
    reward: np.ndarray  # the metric per update (NaN where no episode ended): by default the
    # mean episode reward
    episode_seconds: np.ndarray


def load_curve(run_dir: Path, label: str | None = None, metric: str = "reward",
               max_paper_steps: float | None = None) -> Curve:
    """A run's learning curve from its progress.csv, up to ``max_paper_steps`` if given."""
    path = Path(run_dir) / PROGRESS_FILE
    if not path.is_file():
        raise UsageError(f"run folder {run_dir} has no {PROGRESS_FILE}")
    if metric not in METRICS:
        raise UsageError(f"unknown metric {metric!r} (known: {', '.join(METRICS)})")
    table = np.atleast_1d(np.genfromtxt(path, delimiter=",", names=True))
    column = METRICS[metric][0]
    if column not in table.dtype.names:
        raise UsageError(f"{path} has no column {column}")
    if max_paper_steps is not None:
        table = table[table["paper_steps"] <= max_paper_steps]
        if len(table) == 0:
            raise UsageError(f"{path} has no update within {max_paper_steps:g} paper steps")
    return Curve(label or Path(run_dir).name, table["paper_steps"], table["wall_seconds"],
                 table[column], table["mean_episode_seconds"])


def smooth(values: np.ndarray, window: int) -> np.ndarray:
    """Trailing mean over ``window`` points, ignoring NaNs (episodes too long to end)."""
    out = np.full(values.shape, np.nan)
    for i in range(len(values)):
        chunk = values[max(0, i - window + 1):i + 1]
        if np.isfinite(chunk).any():
            out[i] = np.nanmean(chunk)
    return out


def steps_to_fraction_of_max(curve: Curve, fraction: float = 0.95, window: int = 3
                             ) -> tuple[float | None, float]:
    """(paper steps at which the smoothed reward first reaches ``fraction`` of its maximum,
    that maximum). None when the curve never rises above zero."""
    smoothed = smooth(curve.reward, window)
    if not np.isfinite(smoothed).any() or np.nanmax(smoothed) <= 0:
        return None, float("nan")
    best = float(np.nanmax(smoothed))
    first = int(np.argmax(np.nan_to_num(smoothed, nan=-np.inf) >= fraction * best))
    return float(curve.paper_steps[first]), best


def steps_to_fraction_of_final(curve: Curve, fraction: float = 0.95, window: int = 3
                               ) -> tuple[float | None, float]:
    """(paper steps at which the smoothed reward first reaches ``fraction`` of its final
    smoothed value, that final value). None when the final value is not positive."""
    smoothed = smooth(curve.reward, window)
    final = float(smoothed[-1]) if np.isfinite(smoothed[-1]) else float("nan")
    if not final > 0:
        return None, final
    first = int(np.argmax(np.nan_to_num(smoothed, nan=-np.inf) >= fraction * final))
    return float(curve.paper_steps[first]), final


def steps_to_reward(curve: Curve, threshold: float, window: int = 3) -> float | None:
    """Paper steps at which the smoothed reward first reaches ``threshold`` (None: never).
    With one threshold for every configuration, say plain RL's best, runs whose curves have
    not flattened still compare, where "95 % of its own maximum" does not."""
    smoothed = np.nan_to_num(smooth(curve.reward, window), nan=-np.inf)
    reached = np.flatnonzero(smoothed >= threshold)
    return float(curve.paper_steps[reached[0]]) if reached.size else None


def plot(curves: list[Curve], window: int = 3, ylabel: str = METRICS["reward"][1]):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax_steps, ax_wall) = plt.subplots(1, 2, figsize=(12, 4.5))
    for curve in curves:
        smoothed = smooth(curve.reward, window)
        (line,) = ax_steps.plot(curve.paper_steps / 1e6, smoothed, label=curve.label)
        ax_wall.plot(curve.wall_seconds / 60, smoothed, color=line.get_color(), label=curve.label)
        at, best = steps_to_fraction_of_max(curve, 0.95, window)
        if at is not None:
            ax_steps.axvline(at / 1e6, color=line.get_color(), linestyle=":", alpha=0.7)
    ax_steps.set_xlabel("paper-equivalent steps (simulated s / 5 ms) [M]")
    ax_wall.set_xlabel("wall-clock time on this machine [min]")
    for ax in (ax_steps, ax_wall):
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        ax.legend()
    fig.suptitle(f"Learning curves (smoothed over {window} updates; dotted: 95 % of the maximum)")
    fig.tight_layout()
    return fig


def _main(args: argparse.Namespace) -> int:
    labels = args.labels or [None] * len(args.run_dirs)
    if len(labels) != len(args.run_dirs):
        raise UsageError(f"{len(labels)} labels for {len(args.run_dirs)} run folders")
    curves = [load_curve(run, label, args.metric, args.max_paper_steps)
              for run, label in zip(args.run_dirs, labels, strict=True)]
    level = None
    if args.level_of is not None:
        named = {c.label: c for c in curves}
        if args.level_of not in named:
            raise UsageError(f"--level-of {args.level_of}: no such curve (the curves: "
                             f"{', '.join(named)})")
        level = float(np.nanmax(smooth(named[args.level_of].reward, args.window)))
    summary = {}
    for curve in curves:
        at, best = steps_to_fraction_of_max(curve, 0.95, args.window)
        at_final, final = steps_to_fraction_of_final(curve, 0.95, args.window)
        summary[curve.label] = {"paper_steps_to_95pct_of_max": at, "max_reward": best,
                                "paper_steps_to_95pct_of_final": at_final,
                                "final_reward": final,
                                "paper_steps_total": float(curve.paper_steps[-1]),
                                "wall_minutes_total": float(curve.wall_seconds[-1] / 60)}
        if level is not None:
            summary[curve.label].update(level=level, level_of=args.level_of,
                                        paper_steps_to_level=steps_to_reward(curve, level,
                                                                             args.window))
        reach = f"{at / 1e6:.2f} M" if at is not None else "never"
        reach_final = f"{at_final / 1e6:.2f} M" if at_final is not None else "never"
        print(f"{curve.label}: 95 % of max ({best:.4g}) at {reach} paper steps; 95 % of final "
              f"({final:.4g}) at {reach_final}; {curve.paper_steps[-1] / 1e6:.2f} M steps, "
              f"{curve.wall_seconds[-1] / 60:.1f} min")
    if args.out:
        save_png(plot(curves, args.window, METRICS[args.metric][1]), args.out)
        print(f"wrote {args.out}")
    if args.json:
        write_json(args.json, summary)
    return 0


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m drake_ferl.curves", description=describe(__doc__))
    p.add_argument("run_dirs", type=Path, nargs="+", metavar="RUN_DIR")
    p.add_argument("--labels", nargs="+", help="one legend label per run folder")
    p.add_argument("--window", type=int, default=3, help="smoothing window in updates")
    p.add_argument("--metric", default="reward", choices=tuple(METRICS),
                   help="what to plot and measure (default: the episode reward)")
    p.add_argument("--max-paper-steps", type=float,
                   help="cut every curve at this many paper steps (a common budget)")
    p.add_argument("--level-of", metavar="LABEL",
                   help="also the paper steps at which each curve first reaches the best "
                        "smoothed reward of curve LABEL (the paper's III-B on one level)")
    p.add_argument("--out", type=Path, help="write the plot (PNG)")
    p.add_argument("--json", type=Path, help="write the efficiency figures")
    return run_main(_main, p, argv)


if __name__ == "__main__":
    sys.exit(main())
