"""``python -m drake_ferl.verify``: re-measure the headline figures from the shipped policies.

Every figure that the README's results table and REPORT.md's verdicts rest on is listed, with
the command that measures it and the value and interval that REPORT.md states, in
``analysis/headline_figures.yaml``. This command runs those commands (``python -m
drake_ferl.<tool> ...`` on the slim folders in ``analysis/policies/``, two at a time), prints
each figure beside the stated one, and exits 1 when one falls outside its interval. REPORT.md
shows the same list as a table (``--table`` prints it, and a test keeps the two the same).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import shlex
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from drake_ferl.cli import UsageError, check_writable, describe, require_at_least, run_main, write_json
from drake_ferl.config_io import ConfigError, load_config

REPOSITORY = Path(__file__).resolve().parents[1]
FIGURES_FILE = REPOSITORY / "analysis" / "headline_figures.yaml"
REPORT_FILE = REPOSITORY / "analysis" / "REPORT.md"
TABLE_BEGIN = "<!-- headline figures: python -m drake_ferl.verify --table -->"
TABLE_END = "<!-- end of headline figures -->"
FAILED = 1

# How each tool is told where to write its JSON, and which file then holds it.
OUTPUTS = {"evaluate": ("--json", "out.json", ""), "curves": ("--json", "out.json", ""),
           "gait_quality": ("--out", "out", "gait_quality.json"),
           "push_ceiling": ("--out", "out", "summary.json"),
           "montecarlo": ("--out", "out", "summary.json")}


@dataclasses.dataclass(frozen=True)
class Figure:
    """One headline figure: what it is, how it is measured and what REPORT.md states."""

    claim: str  # the paper's section, e.g. III-A
    what: str  # the figure, in words
    command: str  # arguments of python -m drake_ferl.<tool>, the tool first
    value: tuple[str, ...]  # the keys that lead to the number in the command's JSON
    stated: float  # the value that REPORT.md states
    interval: tuple[float, float]  # the values that still bear REPORT.md's verdict out
    format: str = ".3f"  # how the value is printed
    commit: str | None = None  # the commit that measured it, when not the file's own

    def __post_init__(self) -> None:
        tool = self.command.split()[0] if self.command.split() else ""
        if tool not in OUTPUTS:
            raise ConfigError(f"figure {self.what!r}: command must start with one of "
                              f"{', '.join(OUTPUTS)}, got {self.command!r}")
        low, high = self.interval
        if not low <= self.stated <= high:
            raise ConfigError(f"figure {self.what!r}: stated {self.stated} is outside its "
                              f"interval {list(self.interval)}")

    def show(self, number: float) -> str:
        return format(number, self.format)


@dataclasses.dataclass(frozen=True)
class Figures:
    figures: tuple[Figure, ...]
    date: str  # when the stated values were measured
    commit: str  # the commit of the code that measured them


def load_figures(path: Path = FIGURES_FILE) -> Figures:
    if not path.is_file():
        raise UsageError(f"figures file {path} does not exist (verify runs from a clone of "
                         "the repository, where analysis/ holds the shipped policies)")
    return load_config(Figures, path)


def run_command(command: str, workdir: Path) -> dict:
    """Run ``python -m drake_ferl.<command>`` from the repository; return its JSON."""
    tool, *args = shlex.split(command)
    flag, name, inside = OUTPUTS[tool]
    out = workdir / name
    done = subprocess.run([sys.executable, "-m", f"drake_ferl.{tool}", *args, flag, str(out)],
                          cwd=REPOSITORY, capture_output=True, text=True)
    if done.returncode != 0:
        tail = (done.stderr or done.stdout).strip().splitlines()[-3:]
        raise RuntimeError(f"{tool} {' '.join(args)} exited {done.returncode}: "
                           + " / ".join(tail))
    return json.loads((out / inside if inside else out).read_text())


def pick(data: dict, keys: tuple[str, ...]) -> float:
    """The number at ``keys`` in a JSON document (a key of a list is its index)."""
    for key in keys:
        data = data[int(key)] if isinstance(data, list) else data[key]
    return float(data)


def table(figures: Figures) -> str:
    """The Markdown table of the stated figures, as REPORT.md shows it."""
    lines = [TABLE_BEGIN,
             f"Measured on {figures.date} at commit {figures.commit} (a figure measured at "
             "another commit names it); re-measure them all with `python -m drake_ferl.verify`.",
             "", "| claim | figure | stated | interval | measured by `python -m drake_ferl.` |",
             "|---|---|---|---|---|"]
    for f in figures.figures:
        stated = f.show(f.stated) + (f" (at {f.commit})" if f.commit else "")
        lines.append(f"| {f.claim} | {f.what} | {stated} | "
                     f"{f.show(f.interval[0])}–{f.show(f.interval[1])} | `{f.command}` |")
    return "\n".join([*lines, TABLE_END])


def report_table_problem(report: Path, figures: Figures) -> str | None:
    """Why REPORT.md's copy of the table differs from the figures file (None: it does not)."""
    text = report.read_text()
    if TABLE_BEGIN not in text or TABLE_END not in text:
        return f"{report} has no headline table (between {TABLE_BEGIN!r} and {TABLE_END!r})"
    shown = text[text.index(TABLE_BEGIN):text.index(TABLE_END) + len(TABLE_END)]
    if shown != table(figures):
        return f"{report}'s headline table differs from {FIGURES_FILE.name}; paste --table's"
    return None


def measure(figures: Figures, workers: int, progress=print) -> list[float | str]:
    """Each figure's measured value (or the error that stopped its command), in order."""
    commands = list(dict.fromkeys(f.command for f in figures.figures))
    results: dict[str, dict | str] = {}
    with tempfile.TemporaryDirectory(prefix="verify_") as tmp:
        def one(indexed: tuple[int, str]) -> None:
            index, command = indexed
            start = time.monotonic()
            workdir = Path(tmp) / str(index)
            workdir.mkdir()
            try:
                results[command] = run_command(command, workdir)
            except (RuntimeError, OSError, ValueError) as error:
                results[command] = str(error)
            progress(f"[{len(results)}/{len(commands)}] {time.monotonic() - start:5.0f} s  "
                     f"{command}")

        with ThreadPoolExecutor(max_workers=workers) as pool:
            list(pool.map(one, enumerate(commands)))
    values: list[float | str] = []
    for f in figures.figures:
        data = results[f.command]
        try:
            values.append(data if isinstance(data, str) else pick(data, f.value))
        except (KeyError, TypeError, ValueError) as error:
            values.append(f"no value at {list(f.value)} ({error!r})")
    return values


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m drake_ferl.verify", description=describe(__doc__))
    p.add_argument("--figures", type=Path, default=FIGURES_FILE,
                   help="the figures file (default analysis/headline_figures.yaml)")
    p.add_argument("--only", nargs="+", metavar="CLAIM", help="only these claims (e.g. III-A)")
    p.add_argument("--workers", type=int, default=2, help="commands at once (default 2)")
    p.add_argument("--json", type=Path, help="also write every figure and its measurement here")
    p.add_argument("--table", action="store_true",
                   help="print REPORT.md's table of the stated figures and measure nothing")
    return p


def _verify(args: argparse.Namespace) -> int:
    figures = load_figures(args.figures)
    if args.table:
        print(table(figures))
        return 0
    require_at_least(args.workers, 1, "--workers")
    if args.json is not None:
        check_writable(args.json)
    if args.only:
        claims = {f.claim for f in figures.figures}
        for claim in args.only:
            if claim not in claims:
                raise UsageError(f"--only {claim}: no such claim (the figures have: "
                                 f"{', '.join(sorted(claims))})")
        figures = dataclasses.replace(figures, figures=tuple(
            f for f in figures.figures if f.claim in args.only))
    start = time.monotonic()
    values = measure(figures, args.workers)
    rows, bad = [], 0
    print(f"\n{'claim':<6} {'stated':>8} {'measured':>9}  {'interval':<17} figure")
    for f, value in zip(figures.figures, values, strict=True):
        ok = not isinstance(value, str) and f.interval[0] <= value <= f.interval[1]
        bad += not ok
        shown = value if isinstance(value, str) else f.show(value)
        interval = f"[{f.show(f.interval[0])}, {f.show(f.interval[1])}]"
        print(f"{f.claim:<6} {f.show(f.stated):>8} {shown:>9}  {interval:<17} "
              f"{'' if ok else 'OUTSIDE '}{f.what}")
        rows.append({**dataclasses.asdict(f), "measured": value, "within": ok})
    seconds = time.monotonic() - start
    problem = report_table_problem(REPORT_FILE, figures) if args.figures == FIGURES_FILE \
        and not args.only else None
    if args.json is not None:
        write_json(args.json, {"figures": rows, "seconds": seconds, "report_table": problem})
    print(f"\n{len(rows) - bad} of {len(rows)} figures within REPORT.md's intervals, "
          f"in {seconds / 60:.1f} min")
    if problem:
        print(f"verify: {problem}", file=sys.stderr)
    return FAILED if bad or problem else 0


def main(argv: list[str] | None = None) -> int:
    return run_main(_verify, _parser(), argv)


if __name__ == "__main__":
    sys.exit(main())
