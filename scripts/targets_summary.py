"""Issue 18's push-recovery targets of one or more folders written by
``scripts/push_recovery_targets.sh``, one Markdown table row each (what every note and README
table of analysis/pushes/ reports).

    python scripts/targets_summary.py OUT_DIR [OUT_DIR ...]

Reads ``forward_backward/`` and ``sideways/summary.json`` (montecarlo), ``ceiling_100/
summary.json`` (push_ceiling), ``flat.json`` (evaluate) and ``gait_quality/gait_quality.json``;
a missing file shows as "-". Exits 2 naming a folder that is not there.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

HEADER = ("| folder | forward/backward 10–175 N | sideways 10–100 N | schedule to 100 N "
          "| flat 25 s | correlation; saturated |\n|---|---|---|---|---|---|")


def _load(path: Path) -> dict | None:
    return json.loads(path.read_text()) if path.is_file() else None


def _only_policy(summary: dict) -> object:
    (policy,) = summary["policies"].values()  # the script evaluates one policy folder
    return policy


def _survival(folder: Path, directions: tuple[str, str]) -> str:
    summary = _load(folder / "summary.json")
    if summary is None:
        return "-"
    policy = _only_policy(summary)
    s = policy["survival"]
    low, high = (round(100 * x) for x in s["ci95"])
    by = policy.get("by_direction", {})
    split = ", ".join(f"{d} {round(100 * by[d]['p'])} %" for d in directions if d in by)
    return f"{round(100 * s['p'])} % [{low}, {high}]" + (f" ({split})" if split else "")


def _schedule(path: Path) -> str:
    summary = _load(path)
    if summary is None:
        return "-"
    (row,) = _only_policy(summary)
    return f"{row['survived']}/{row['n']}"


def _flat(path: Path) -> str:
    flat = _load(path)
    if flat is None:
        return "-"
    episodes = flat["episodes"]
    whole = sum(1 for e in episodes if not e["fell"])
    mean = flat["mean"]
    return f"{whole}/{len(episodes)}, {mean['mean_vx']:.3f} m/s, {mean['lateral_drift']:.2f} m drift"


def _quality(path: Path) -> str:
    quality = _load(path)
    if quality is None:
        return "-"
    metrics = _only_policy(quality)
    return (f"{metrics['reference_correlation']:.2f}; "
            f"{100 * metrics['torque_saturated_fraction']:.2f} %")


def row(folder: Path) -> str:
    """One table row of the targets written into ``folder``."""
    return " | ".join([
        f"| {folder}", _survival(folder / "forward_backward", ("x+", "x-")),
        _survival(folder / "sideways", ("y+", "y-")), _schedule(folder / "ceiling_100" / "summary.json"),
        _flat(folder / "flat.json"), _quality(folder / "gait_quality" / "gait_quality.json")]) + " |"


def main(argv: list[str]) -> int:
    if not argv:
        print(__doc__, file=sys.stderr)
        return 2
    missing = [a for a in argv if not Path(a).is_dir()]
    if missing:
        print(f"targets_summary: not a folder: {', '.join(missing)}", file=sys.stderr)
        return 2
    print(HEADER)
    for folder in argv:
        print(row(Path(folder)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
