"""Servo saturation of the servo-effort push-recovery runs, by update and by checkpoint
(issue 18).

For each run folder here (``RUN/progress.csv`` and ``RUN/config.yaml``, the training's own;
``RUN/best/selection.json``, what ``promote --max-saturation`` wrote, and
``RUN/checkpoint_saturation.json``, from checkpoint_saturation.py, where they exist), draws
- the training's saturated share of control steps: ``-term_saturation / saturation_cost``
  (exploration noise on, pushes of the run's schedule);
- each checkpoint's saturation walking alone 10 s (``gait_quality``, validation seed 2000,
  noise off), the FERL criterion's measure;
- with promote's table, each checkpoint's validation survival (25 s under the paper's
  schedule to 100 N, seeds 2000-2009).
Writes saturation_by_checkpoint.png. Usage: python analysis/pushes/recovery_effort/plot_effort.py
"""
import csv
import json
from pathlib import Path

import matplotlib
import yaml

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

here = Path(__file__).resolve().parent
runs = sorted(p.parent for p in here.glob("*/progress.csv"))
columns = min(3, len(runs))
rows_of_panels = -(-len(runs) // columns)
fig, axes = plt.subplots(rows_of_panels, columns, figsize=(6.5 * columns, 6.2 * rows_of_panels),
                         squeeze=False)
for ax in axes.flat[len(runs):]:
    ax.set_visible(False)
for ax, run in zip(axes.flat, runs):
    config = yaml.safe_load((run / "config.yaml").read_text())
    cost = config["env"]["saturation_cost"]
    rows = list(csv.DictReader((run / "progress.csv").open()))
    grace = config["env"].get("saturation_grace", 0.0)
    charged = "" if not grace else f", charged ones only (grace {grace:g} s after a push)"
    ax.plot([int(r["env_steps"]) for r in rows],
            [-100 * float(r["term_saturation"]) / cost for r in rows], "-",
            label=f"training: control steps with a servo saturated, % (noise on{charged})")
    measured = {}  # env steps -> saturation walking alone, seed 2000 (both files measure it)
    selection = run / "best" / "selection.json"
    if selection.exists():
        table = json.loads(selection.read_text())["checkpoints"]
        measured.update((r["env_steps"], r.get("servo_saturated_fraction")) for r in table)
        ax.plot([r["env_steps"] for r in table], [100 * r["survived_fraction"] for r in table],
                "s--", label="25 s under the schedule to 100 N, % of 10 (seeds 2000-2009)")
    if (run / "checkpoint_saturation.json").exists():
        table = json.loads((run / "checkpoint_saturation.json").read_text())["checkpoints"]
        measured.update((r["env_steps"], r["seed2000"]) for r in table)
    measured = sorted((steps, value) for steps, value in measured.items() if value is not None)
    ax.plot([steps for steps, _ in measured], [100 * value for _, value in measured], "o-",
            label="checkpoint alone 10 s: samples saturated, % (gait_quality, seed 2000)")
    ax.axhline(5, color="k", lw=0.8, ls=":", label="FERL gait: saturated < 5 %")
    source = "/".join(config["init_from"].split("/")[-2:])
    ax.set_xlabel(f"env steps (after the warm start from {source})")
    ax.set_ylabel("%")
    pushes = config["env"]["perturbation"]
    calm = pushes.get("calm_fraction", 0.0)
    ceiling = (f"pushes to {pushes['force_max']:g} N"
               if not config.get("push_curriculum", {}).get("enabled")
               else f"push curriculum from {config['push_curriculum']['start_force_max']:g} N")
    ceiling += f", {100 * calm:g} % of episodes calm" if calm else ""
    ax.set_title(f"{run.name}\nsaturation cost {cost:g} per step, {ceiling}", fontsize=10)
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=1)
fig.subplots_adjust(hspace=0.85, wspace=0.25)  # room for each panel's legend below it
fig.savefig(here / "saturation_by_checkpoint.png", dpi=120, bbox_inches="tight")
print(f"wrote {here / 'saturation_by_checkpoint.png'}")
