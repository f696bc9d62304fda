"""``python -m drake_ferl.sweep_report``: the tables and figures of a sweep (sections III-A/B).

Usage::

    python -m drake_ferl.sweep_report [--grid FILE.yaml] [--runs runs/sweep] --out DIR

Reads the run folders that ``python -m drake_ferl.sweep`` made for the grid and writes to DIR:

Learning-efficiency numbers (steps to 95 %, final reward) come from runs that trained their
whole budget; an entry's curves average its finished seeds, and an entry with none
finished yet shows its runs so far, marked "in training".

- ``learning_curves.png`` (walking, Figure 6), ``learning_curves_push.png`` (walking trained
  with pushes, Figure 8) and ``learning_curves_stairs.png``: per entry, the mean
  training-episode reward over its seeds (line) and their range (band), against
  paper-equivalent steps and against wall-clock; the reference alone's evaluation return on
  the same task (pushed for the push figure) is a dashed line. Each figure holds one task's
  reward only: Table III's two tasks score differently; ``learning_curves_stairs_top.png``
  shows the fraction of the stairs' training episodes that reached the top and
  ``learning_curves_stairs_rise.png`` the step height they trained on (the riser curriculum);
- ``efficiency.csv`` / ``efficiency.md``: per entry, the seeds trained and their budget, paper
  steps to 95 % of each seed's maximum smoothed reward (mean, sd, per seed), paper steps to
  plain RL's best (the mean of its seeds' maximum smoothed rewards on the same task, pushes
  and config: one level for every configuration, which still compares curves that have not
  flattened) and how many seeds reached it, the final and maximum rewards, wall-clock
  minutes, the flat and pushed evaluations, and the gait metrics; the learning-curve figures
  draw plain RL's best as a dotted line;
- ``gait/<entry>.png`` and ``gait/<entry>.html``: the snapshot strip and Meshcat replay of
  the entry's first seed, and ``gait_strips.png``: every entry's strip in one figure
  (Figure 5);
- ``report.json``: everything above as numbers, per seed.

A run still training is reported with the steps it has; the table says how many.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import shutil
import sys
from pathlib import Path

import numpy as np

from drake_ferl.cli import UsageError, describe, run_main, write_json
from drake_ferl.config_io import atomic_write_text
from drake_ferl.curves import (
    METRICS,
    load_curve,
    smooth,
    steps_to_fraction_of_max,
    steps_to_reward,
)
from drake_ferl.figures import save_png
from drake_ferl.gait_quality import SUMMARY_FILE as GAIT_SUMMARY
from drake_ferl.runs import PROGRESS_FILE, read_state
from drake_ferl.sweep import (
    EVALUATION_FILE,
    GAIT_DIR,
    PUSH_EVALUATION_FILE,
    SweepEntry,
    expand,
    load_grid,
    run_name,
)

SMOOTHING = 3  # PPO updates, as curves.py
GAIT_COLUMNS = ("reference_correlation", "duty_factor_mean", "duty_factor_asymmetry",
                "range_symmetry_index", "trunk_roll_std_deg", "trunk_pitch_std_deg",
                "foot_clearance_mm", "command_step_mean", "command_high_frequency_fraction",
                "torque_peak", "torque_saturated_fraction")


@dataclasses.dataclass
class RunResult:
    name: str
    seed: int | None
    env_steps: int
    finished: bool
    curve: object | None  # curves.Curve of the mean episode reward
    goal_curve: object | None  # stairs: curves.Curve of the training episodes reaching the top
    rise_curve: object | None  # stairs: curves.Curve of the step height trained on (curriculum)
    evaluation: dict | None
    evaluation_push: dict | None
    gait: dict | None
    gait_folder: Path | None


def _read_json(path: Path) -> dict | None:
    return json.loads(path.read_text()) if path.is_file() else None


def read_run(out: Path, entry: SweepEntry, seed: int | None) -> RunResult:
    name = run_name(entry, seed)
    run_dir = out / name
    curve = goal_curve = rise_curve = None
    if seed is not None and (run_dir / PROGRESS_FILE).is_file():
        try:
            curve = load_curve(run_dir, name)
            if entry.task == "stairs":
                goal_curve = load_curve(run_dir, name, metric="reached_goal")
                rise_curve = load_curve(run_dir, name, metric="stairs_rise")
        except UsageError:
            pass  # a progress.csv with no update yet (or from before reached_goal_fraction)
        if rise_curve is not None and not np.isfinite(rise_curve.reward).any():
            rise_curve = None  # trained before progress.csv had the column
    state = read_state(run_dir)
    gait = _read_json(run_dir / GAIT_DIR / GAIT_SUMMARY)
    return RunResult(
        name=name, seed=seed, env_steps=int(state.get("env_steps", 0)),
        finished=bool(state.get("finished", seed is None)), curve=curve, goal_curve=goal_curve,
        rise_curve=rise_curve,
        evaluation=_read_json(run_dir / EVALUATION_FILE),
        evaluation_push=_read_json(run_dir / PUSH_EVALUATION_FILE),
        gait=None if gait is None else gait["policies"][name if seed is not None else "reference"],
        gait_folder=run_dir / GAIT_DIR / (name if seed is not None else "reference"))


def _mean_sd(values: list[float]) -> tuple[float, float]:
    finite = [v for v in values if v is not None and math.isfinite(v)]
    if not finite:
        return math.nan, math.nan
    return float(np.mean(finite)), float(np.std(finite, ddof=1)) if len(finite) > 1 else math.nan


def finished_curves(runs: list[RunResult], budget: int) -> list:
    """The reward curves of the runs that trained their whole budget."""
    return [r.curve for r in runs if r.curve is not None and r.finished and r.env_steps >= budget]


def baseline_reward(entries: list[tuple[SweepEntry, list[RunResult]]], entry: SweepEntry,
                    budget: int) -> float | None:
    """Plain RL's best training reward for ``entry``'s comparison: the mean over the finished
    seeds of the plain-RL entry with the same task, pushes and config file (so the same
    Table III reward and episode rules) of each seed's maximum smoothed reward. None when
    the grid has no such entry, or none of its seeds has finished."""
    for other, runs in entries:
        if (other.train and not other.reference and other.task == entry.task
                and other.perturb == entry.perturb and other.config == entry.config):
            bests = [steps_to_fraction_of_max(c, 0.95, SMOOTHING)[1]
                     for c in finished_curves(runs, budget)]
            bests = [b for b in bests if math.isfinite(b)]
            return float(np.mean(bests)) if bests else None
    return None


def entry_row(entry: SweepEntry, runs: list[RunResult], budget: int,
              baseline: float | None = None) -> dict:
    """The entry's line of the efficiency table (means over its seeds, and per seed). The
    learning-efficiency numbers use only runs that trained their whole budget: a run still
    training has not reached its maximum yet. ``baseline``: plain RL's best reward on the
    same task (``baseline_reward``), the common level every configuration is timed to."""
    row: dict = {"entry": entry.name, "weight": entry.weight if entry.reference else None,
                 "plain_rl": not entry.reference, "trained": entry.train,
                 "seeds": [r.seed for r in runs], "env_steps": [r.env_steps for r in runs],
                 "finished": [r.finished for r in runs]}
    curves = finished_curves(runs, budget)
    row["seeds_complete"] = len(curves)
    if curves:
        reach = [steps_to_fraction_of_max(c, 0.95, SMOOTHING) for c in curves]
        row["paper_steps_to_95pct_of_max"] = [at for at, _ in reach]
        row["paper_steps_to_95pct_mean"], row["paper_steps_to_95pct_sd"] = _mean_sd(
            [at for at, _ in reach])
        row["max_reward_mean"], _ = _mean_sd([best for _, best in reach])
        finals = [float(smooth(c.reward, SMOOTHING)[-1]) for c in curves]
        row["final_reward"] = finals
        row["final_reward_mean"], row["final_reward_sd"] = _mean_sd(finals)
        row["wall_minutes"] = [float(c.wall_seconds[-1] / 60) for c in curves]
        row["paper_steps_trained"] = [float(c.paper_steps[-1]) for c in curves]
        if baseline is not None and entry.train:
            reached = [steps_to_reward(c, baseline, SMOOTHING) for c in curves]
            row["baseline_reward"] = baseline
            row["paper_steps_to_baseline"] = reached
            row["paper_steps_to_baseline_mean"], _ = _mean_sd(reached)
            row["baseline_reached"] = sum(at is not None for at in reached)
    for key, attr in (("eval", "evaluation"), ("pushed", "evaluation_push")):
        evaluations = [getattr(r, attr) for r in runs if getattr(r, attr) is not None]
        if evaluations:
            means = [e["mean"] for e in evaluations]
            row[f"{key}_survived"] = float(np.mean([m["survived_fraction"] for m in means]))
            row[f"{key}_survival_time"] = float(np.mean([m["survival_time"] for m in means]))
            row[f"{key}_mean_vx"] = float(np.mean([m["mean_vx"] for m in means]))
            row[f"{key}_lateral_drift"] = float(np.mean([m["lateral_drift"] for m in means]))
            row[f"{key}_episodes"] = int(sum(len(e["episodes"]) for e in evaluations))
            if all("reached_top_fraction" in m for m in means):  # the stairs task
                row[f"{key}_reached_top"] = float(np.mean([m["reached_top_fraction"]
                                                           for m in means]))
                row[f"{key}_steps_climbed"] = float(np.mean([m["steps_climbed"] for m in means]))
    gaits = [r.gait for r in runs if r.gait is not None and r.gait.get("valid")]
    row["gait_valid_runs"] = len(gaits)
    for column in GAIT_COLUMNS:
        row[f"gait_{column}"] = (float(np.mean([g[column] for g in gaits])) if gaits
                                 else math.nan)
    return row


def figure_baseline(rows: list[dict], group: list[tuple[SweepEntry, list[RunResult]]]
                    ) -> float | None:
    """Plain RL's best for one figure: the level its entries' rows share (rows still in
    training have none yet), or None when they have none or several."""
    names = {entry.name for entry, _ in group}
    levels = {row["baseline_reward"] for row in rows
              if row["entry"] in names and row.get("baseline_reward") is not None}
    return levels.pop() if len(levels) == 1 else None


# --- figures --------------------------------------------------------------------------------

CURVE_FIGURES = {("walk", False): "learning_curves.png", ("walk", True): "learning_curves_push.png",
                 ("stairs", False): "learning_curves_stairs.png",
                 ("stairs", True): "learning_curves_stairs_push.png"}
GOAL_FIGURE_SUFFIX = "_top.png"  # learning_curves_stairs_top.png: the episodes reaching the top
RISE_FIGURE_SUFFIX = "_rise.png"  # learning_curves_stairs_rise.png: the riser curriculum
REWARD_LABEL = "mean training-episode reward (Table III)"


def plotted_curves(runs: list[RunResult], curve_of) -> tuple[list, bool]:
    """The curves an entry's line averages: those of its finished runs, so that a seed still
    training does not cut the mean short; an entry with none finished shows its runs so far
    (the bool says so)."""
    finished = [curve_of(r) for r in runs if r.finished and curve_of(r) is not None]
    if finished:
        return finished, False
    return [curve_of(r) for r in runs if curve_of(r) is not None], True


def plot_learning_curves(entries: list[tuple[SweepEntry, list[RunResult]]],
                         reference_return: float | None, title: str,
                         curve_of=lambda run: run.curve, ylabel: str = REWARD_LABEL,
                         baseline: float | None = None):
    """Per entry the mean curve over its seeds and their range; ``reference_return`` (dashed)
    and ``baseline``, plain RL's best reward (dotted), as levels to read the curves against."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax_steps, ax_wall) = plt.subplots(1, 2, figsize=(13, 4.8))
    for entry, runs in entries:
        curves, training = plotted_curves(runs, curve_of)
        if not curves:
            continue
        length = min(len(c.reward) for c in curves)
        rewards = np.array([smooth(c.reward, SMOOTHING)[:length] for c in curves])
        steps = curves[0].paper_steps[:length] / 1e6
        wall = np.mean([c.wall_seconds[:length] for c in curves], axis=0) / 60
        label = (f"{entry.name} ({len(curves)} seed{'s' if len(curves) > 1 else ''}"
                 f"{', in training' if training else ''})")
        (line,) = ax_steps.plot(steps, rewards.mean(axis=0), label=label)
        ax_wall.plot(wall, rewards.mean(axis=0), color=line.get_color(), label=label)
        if len(curves) > 1:
            for ax, x in ((ax_steps, steps), (ax_wall, wall)):
                ax.fill_between(x, rewards.min(axis=0), rewards.max(axis=0),
                                color=line.get_color(), alpha=0.15, linewidth=0)
    top = max(float(np.nanmax(smooth(curve_of(r).reward, SMOOTHING))) for _, runs in entries
              for r in runs if curve_of(r) is not None)
    for ax in (ax_steps, ax_wall):
        if reference_return is not None and reference_return <= 1.5 * top:
            ax.axhline(reference_return, color="grey", linestyle="--", linewidth=1,
                       label="reference alone (evaluation return)")
        elif reference_return is not None:  # a line far above would flatten the curves
            ax.text(0.01, 0.98, f"reference alone, evaluation return: {reference_return:.0f} "
                    "(off the scale)", transform=ax.transAxes, va="top", fontsize=8,
                    color="grey")
        if baseline is not None:
            ax.axhline(baseline, color="black", linestyle=":", linewidth=1,
                       label=f"plain RL's best ({baseline:.0f})")
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
    ax_steps.set_xlabel("paper-equivalent steps (simulated s / 5 ms) [M]")
    ax_wall.set_xlabel("wall-clock per run on this machine [min] (mean over seeds)")
    ax_steps.legend(fontsize=8)
    fig.suptitle(f"{title}: mean over seeds, band = their range (smoothed over {SMOOTHING} "
                 "updates)")
    fig.tight_layout()
    return fig


def plot_strips(strips: list[tuple[str, Path]]):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.image as mpimg
    import matplotlib.pyplot as plt

    images = [(label, mpimg.imread(path)) for label, path in strips]
    height = sum(img.shape[0] for _, img in images) / 100
    fig, axes = plt.subplots(len(images), 1, figsize=(images[0][1].shape[1] / 100, height),
                             squeeze=False)
    for ax, (_, image) in zip(axes[:, 0], images, strict=True):
        ax.imshow(image)
        ax.axis("off")
    fig.tight_layout(pad=0.2)
    return fig


# --- tables ---------------------------------------------------------------------------------

TABLE = (  # (column, header, format); paper steps are shown in millions
    ("entry", "configuration", "{}"),
    ("seeds_done", "seeds (trained / budget)", "{}"),
    ("paper_steps_to_95pct_mean", "paper steps to 95 % of max [M]", "{:.2f}"),
    ("paper_steps_to_95pct_sd", "sd [M]", "{:.2f}"),
    ("paper_steps_to_baseline_cell", "paper steps to plain RL's best [M] (seeds reaching it)",
     "{}"),
    ("final_reward_mean", "final reward", "{:.0f}"),
    ("eval_survived", "survived 25 s", "{:.0%}"),
    ("eval_reached_top", "reached the top", "{:.0%}"),
    ("eval_steps_climbed", "steps climbed", "{:.1f}"),
    ("eval_mean_vx", "speed [m/s]", "{:.3f}"),
    ("eval_lateral_drift", "drift [m]", "{:.2f}"),
    ("pushed_survived", "survived 25 s, pushes", "{:.0%}"),
    ("pushed_survival_time", "mean survival, pushes [s]", "{:.1f}"),
    ("gait_reference_correlation", "corr. with reference", "{:.2f}"),
    ("gait_duty_factor_mean", "duty factor", "{:.2f}"),
    ("gait_foot_clearance_mm", "clearance [mm]", "{:.1f}"),
    ("gait_command_step_mean", "mean abs dq_cmd [rad]", "{:.4f}"),
    ("gait_command_high_frequency_fraction", "cmd power > 5 Hz", "{:.3f}"),
    ("gait_torque_peak", "peak torque [N m]", "{:.2f}"),
)


def _cell(value, fmt: str) -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "–"
    return fmt.format(value)


def _shown(row: dict) -> dict:
    """The row as the table shows it: seeds done, paper steps in millions, and the steps to
    plain RL's best with how many seeds got there."""
    row = {**row, "seeds_done": f"{row['seeds_complete']} / {len(row['seeds'])}"
           if row["trained"] else "not trained"}
    for key in ("paper_steps_to_95pct_mean", "paper_steps_to_95pct_sd"):
        if row.get(key) is not None:
            row[key] = row[key] / 1e6
    if row.get("paper_steps_to_baseline") is not None:
        at = row["paper_steps_to_baseline_mean"]
        row["paper_steps_to_baseline_cell"] = (
            f"{f'{at / 1e6:.2f}' if math.isfinite(at) else 'not reached'} "
            f"({row['baseline_reached']}/{row['seeds_complete']})")
    return row


def markdown_table(rows: list[dict]) -> str:
    """The efficiency table; columns no entry has (stairs columns on flat ground, say) are
    left out."""
    shown = [_shown(row) for row in rows]
    table = [c for c in TABLE if c[0] in ("entry", "seeds_done") or any(
        _cell(r.get(c[0]), c[2]) != "–" for r in shown)]
    lines = ["| " + " | ".join(h for _, h, _ in table) + " |",
             "|" + "---|" * len(table)]
    for row in shown:
        lines.append("| " + " | ".join(_cell(row.get(k), f) for k, _, f in table) + " |")
    return "\n".join(lines) + "\n"


def csv_table(rows: list[dict]) -> str:
    columns = [k for k, _, _ in TABLE if k not in ("seeds_done", "paper_steps_to_baseline_cell")]
    columns += ["paper_steps_to_baseline_mean", "baseline_reached", "baseline_reward",
                "eval_episodes", "pushed_episodes", "gait_valid_runs",
                *(f"gait_{c}" for c in GAIT_COLUMNS if f"gait_{c}" not in {k for k, _, _ in TABLE})]
    out = [",".join(["entry", "seeds", *columns[1:]])]
    for row in rows:
        cells = [row["entry"], " ".join(str(s) for s in row["seeds"])]
        for column in columns[1:]:
            value = row.get(column)
            cells.append("" if value is None or (isinstance(value, float) and
                                                 not math.isfinite(value)) else f"{value:.6g}")
        out.append(",".join(cells))
    return "\n".join(out) + "\n"


# --- the command ----------------------------------------------------------------------------

def _report(args: argparse.Namespace) -> int:
    config = load_grid(args.grid)
    if not args.runs.is_dir():
        raise UsageError(f"--runs {args.runs} does not exist (run python -m drake_ferl.sweep)")
    by_entry: dict[str, list[RunResult]] = {e.name: [] for e in config.entries}
    for entry, seed in expand(config):
        by_entry[entry.name].append(read_run(args.runs, entry, seed))
    entries = [(e, by_entry[e.name]) for e in config.entries]
    rows = [entry_row(e, runs, config.timesteps, baseline_reward(entries, e, config.timesteps))
            for e, runs in entries]
    args.out.mkdir(parents=True, exist_ok=True)
    figures = []
    for (task, perturb), name in CURVE_FIGURES.items():
        group = [(e, runs) for e, runs in entries if e.train and e.task == task
                 and e.perturb == perturb and any(r.curve is not None for r in runs)]
        if not group:
            continue
        reference = next((runs[0] for e, runs in entries if not e.train and e.task == task), None)
        evaluation = reference and (reference.evaluation_push if perturb else reference.evaluation)
        title = f"Learning curves, {task}" + (", trained with the paper's pushes" if perturb else "")
        save_png(plot_learning_curves(group, evaluation["mean"]["return"] if evaluation else None,
                                   title, baseline=figure_baseline(rows, group)), args.out / name)
        figures.append(name)
        if any(r.goal_curve is not None for _, runs in group for r in runs):
            goal_name = name.removesuffix(".png") + GOAL_FIGURE_SUFFIX
            save_png(plot_learning_curves(group, None, title, curve_of=lambda run: run.goal_curve,
                                       ylabel=METRICS["reached_goal"][1]), args.out / goal_name)
            figures.append(goal_name)
        if any(r.rise_curve is not None for _, runs in group for r in runs):
            rise_name = name.removesuffix(".png") + RISE_FIGURE_SUFFIX
            save_png(plot_learning_curves(group, None, title, curve_of=lambda run: run.rise_curve,
                                       ylabel=METRICS["stairs_rise"][1]), args.out / rise_name)
            figures.append(rise_name)
    strips = []
    for entry, runs in entries:
        first = next((r for r in runs if r.gait_folder and (r.gait_folder / "strip.png").is_file()),
                     None)
        if first is None:
            continue
        gait_out = args.out / "gait"
        gait_out.mkdir(exist_ok=True)
        for suffix, source in ((".png", "strip.png"), (".html", "replay.html")):
            if (first.gait_folder / source).is_file():
                shutil.copyfile(first.gait_folder / source, gait_out / f"{entry.name}{suffix}")
        strips.append((entry.name, gait_out / f"{entry.name}.png"))
    if strips:
        save_png(plot_strips(strips), args.out / "gait_strips.png")
    atomic_write_text(args.out / "efficiency.md", markdown_table(rows))
    atomic_write_text(args.out / "efficiency.csv", csv_table(rows))
    write_json(args.out / "report.json", {
        "budget_env_steps": config.timesteps, "rows": rows,
        "runs": {r.name: {"seed": r.seed, "env_steps": r.env_steps, "finished": r.finished,
                          "evaluation": r.evaluation and r.evaluation["mean"],
                          "evaluation_push": r.evaluation_push and r.evaluation_push["mean"],
                          "gait": r.gait}
                 for runs in by_entry.values() for r in runs}})
    print(markdown_table(rows))
    print(f"wrote {args.out}/{{{','.join(figures + ['efficiency.md', 'efficiency.csv', 'report.json'])}}}"
          + (", gait_strips.png and gait/" if strips else ""))
    return 0


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m drake_ferl.sweep_report",
                                description=describe(__doc__))
    p.add_argument("--grid", type=Path, metavar="FILE.yaml", help="the sweep's grid (default: "
                   "the weight sweep)")
    p.add_argument("--runs", type=Path, default=Path("runs/sweep"),
                   help="the sweep's --out (default runs/sweep)")
    p.add_argument("--out", type=Path, required=True, help="where the tables and figures go")
    return p


def main(argv: list[str] | None = None) -> int:
    return run_main(_report, _parser(), argv)


if __name__ == "__main__":
    sys.exit(main())
