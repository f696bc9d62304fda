"""``python -m drake_ferl.rise_plot``: stairs success against the riser height, one line per
controller, from ``evaluate --task stairs --rise R --json`` files (issue 19's plot).

Each series is a label and the evaluation files of one controller at several rises. A point is
the share of the file's episodes that reached the top landing, with its Wilson 95 % interval
as an error bar; the rise is read from the file's own settings, so a file cannot be put at the
wrong height. Two files of one series at the same rise are pooled (their episodes added).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from pathlib import Path

from drake_ferl.cli import UsageError, check_writable, describe, run_main, write_json
from drake_ferl.figures import save_png
from drake_ferl.statistics import wilson_interval


@dataclasses.dataclass(frozen=True)
class RisePoint:
    rise_mm: float
    reached: int  # episodes that reached the top
    episodes: int
    steps_climbed: float  # mean over the episodes

    @property
    def fraction(self) -> float:
        return self.reached / self.episodes

    @property
    def interval(self) -> tuple[float, float]:
        return wilson_interval(self.reached, self.episodes)


def read_point(path: Path) -> RisePoint:
    """One evaluation file's rise, episodes reaching the top and mean steps climbed."""
    try:
        data = json.loads(Path(path).read_text())
        settings, episodes = data["settings"], data["episodes"]
    except (OSError, ValueError, KeyError, TypeError) as error:
        raise UsageError(f"{path} is not an evaluate --json file: {error}") from None
    if settings.get("task") != "stairs" or not episodes or "reached_top" not in episodes[0]:
        raise UsageError(f"{path} is not a stairs evaluation (task {settings.get('task')!r}); "
                         "run evaluate with --task stairs or a stairs policy")
    rise = settings.get("stairs_rise")
    if rise is None:
        raise UsageError(f"{path} does not record its stairs rise")
    reached = sum(bool(e["reached_top"]) for e in episodes)
    climbed = sum(float(e.get("steps_climbed", 0.0)) for e in episodes) / len(episodes)
    return RisePoint(round(1000.0 * float(rise), 3), reached, len(episodes), climbed)


def _direction(path: Path) -> str:
    """Which way the file's flight went ("up" for files from before the flight down)."""
    try:
        return json.loads(Path(path).read_text())["settings"].get("stairs_direction", "up")
    except (OSError, ValueError, KeyError, TypeError, AttributeError) as error:
        raise UsageError(f"{path} is not an evaluate --json file: {error}") from None


def series_points(paths: list[Path]) -> list[RisePoint]:
    """The points of one series, sorted by rise, files at one rise pooled."""
    pooled: dict[float, list[RisePoint]] = {}
    directions = {_direction(path): path for path in paths}
    if len(directions) > 1:
        raise UsageError("a series mixes flights up and down ("
                         + ", ".join(f"{d}: {p}" for d, p in directions.items())
                         + "); give each direction its own series")
    for path in paths:
        point = read_point(path)
        pooled.setdefault(point.rise_mm, []).append(point)
    points = []
    for rise, group in sorted(pooled.items()):
        episodes = sum(p.episodes for p in group)
        points.append(RisePoint(rise, sum(p.reached for p in group), episodes,
                                sum(p.steps_climbed * p.episodes for p in group) / episodes))
    return points


def plot(series: dict[str, list[RisePoint]], title: str):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.5, 4.5 + 0.25 * len(series)))
    for index, (label, points) in enumerate(series.items()):
        x = [p.rise_mm + 0.08 * (index - (len(series) - 1) / 2) for p in points]  # no overlap
        y = [p.fraction for p in points]
        low = [p.fraction - p.interval[0] for p in points]
        high = [p.interval[1] - p.fraction for p in points]
        ax.errorbar(x, y, yerr=[low, high], marker="o", capsize=3, linestyle=":", label=label)
    ax.set_xlabel("riser height [mm]")
    ax.set_ylabel("episodes reaching the top landing")
    ax.set_ylim(-0.05, 1.05)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=1)
    ax.set_title(title, fontsize=10)
    fig.tight_layout()
    return fig


def _main(args: argparse.Namespace) -> int:
    for output in (args.out, args.json):
        if output is not None:
            check_writable(output)
    series = {}
    for label, *paths in args.series:
        if not paths:
            raise UsageError(f"--series {label!r} names no evaluation file")
        if label in series:
            raise UsageError(f"--series {label!r} is given twice")
        series[label] = series_points([Path(p) for p in paths])
    for label, points in series.items():
        cells = ", ".join(f"{p.rise_mm:g} mm {p.reached}/{p.episodes}" for p in points)
        print(f"{label}: {cells}")
    save_png(plot(series, args.title), args.out)
    print(f"wrote {args.out}")
    if args.json:
        write_json(args.json, {label: [{**dataclasses.asdict(p), "fraction": p.fraction,
                                        "ci95": list(p.interval)} for p in points]
                               for label, points in series.items()})
    return 0


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m drake_ferl.rise_plot", description=describe(__doc__))
    p.add_argument("--series", nargs="+", action="append", required=True,
                   metavar=("LABEL", "JSON"), help="a label and its evaluate --json files")
    p.add_argument("--out", type=Path, required=True, help="the plot (PNG)")
    p.add_argument("--json", type=Path, help="also write the points")
    p.add_argument("--title", default="Stairs: reaching the top against the riser height "
                                       "(Wilson 95 % intervals)")
    return run_main(_main, p, argv)


if __name__ == "__main__":
    sys.exit(main())
