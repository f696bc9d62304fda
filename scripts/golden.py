"""Record, or compare, the golden set that shows a refactor changed no behaviour.

    python scripts/golden.py record DIR        # run the four commands, write their outputs
    python scripts/golden.py compare OLD NEW   # byte-compare two recordings; exit 1 if any differ

The set (issue 16): ``evaluate`` of the shipped walker over 3 seeds, ``montecarlo`` records of
12 trials (walker and reference), ``feasibility`` of the default gait, and the progress.csv of
a 2-update ``train`` run without its wall-clock column (and the feasibility report without its
``seconds``, the time the pass took). Run ``record`` at the commit before a
change and again after it, from the same folder, so that paths recorded inside the files are
the same; ``compare`` then says which files differ.
"""

from __future__ import annotations

import csv
import io
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
WALKER = "analysis/policies/ferl_walk_w0.2"
FAST_GAIT = "drake_ferl/configs/gait_fast.yaml"
WALL_COLUMNS = ("wall_seconds",)


def commands(out: Path) -> list[list[str]]:
    return [
        ["evaluate", WALKER, "--episodes", "3", "--json", str(out / "evaluate.json")],
        ["montecarlo", WALKER, "--reference-only", "--gait", FAST_GAIT, "--trials", "12",
         "--seed", "0", "--workers", "1", "--out", str(out / "montecarlo")],
        ["feasibility", "--json", str(out / "feasibility.json")],
        ["train", "--timesteps", "40960", "--run-dir", str(out / "train"), "--seed", "0"],
    ]


def record(out: Path) -> int:
    out.mkdir(parents=True, exist_ok=False)
    for args in commands(out):
        print("+ python -m drake_ferl." + " ".join(args), flush=True)
        subprocess.run([sys.executable, "-m", f"drake_ferl.{args[0]}", *args[1:]], cwd=ROOT,
                       check=True, stdout=subprocess.DEVNULL)
    progress = (out / "train" / "progress.csv").read_text()
    rows = list(csv.DictReader(io.StringIO(progress)))
    kept = [c for c in rows[0] if c not in WALL_COLUMNS]
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, kept, extrasaction="ignore", lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    (out / "progress_without_wall.csv").write_text(buffer.getvalue())
    report = json.loads((out / "feasibility.json").read_text())
    report.pop("seconds")  # how long the pass took: wall clock, like progress.csv's column
    (out / "feasibility_without_wall.json").write_text(json.dumps(report, indent=1) + "\n")
    return 0


def golden_files(folder: Path) -> list[Path]:
    return [folder / "evaluate.json", folder / "montecarlo" / "records.jsonl",
            folder / "feasibility_without_wall.json", folder / "progress_without_wall.csv"]


def compare(old: Path, new: Path) -> int:
    differ = 0
    for a, b in zip(golden_files(old), golden_files(new), strict=True):
        same = a.is_file() and b.is_file() and a.read_bytes() == b.read_bytes()
        differ += not same
        print(f"{'same   ' if same else 'DIFFERS'} {a.relative_to(old)}")
    return 1 if differ else 0


def main(argv: list[str]) -> int:
    if len(argv) == 2 and argv[0] == "record":
        return record(Path(argv[1]))
    if len(argv) == 3 and argv[0] == "compare":
        return compare(Path(argv[1]), Path(argv[2]))
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
