"""Servo saturation and validation survival of the step-timing run's checkpoints (issue 18).

Reads run_1.2M/gait_quality_by_checkpoint_seed{2000,1000}.json (``python -m
drake_ferl.gait_quality`` over every exported checkpoint, folder names tNNNNNNN = env steps,
``--seed 2000``: a validation seed, and the default 1000) and run_1.2M/selection.json
and run_1.2M/selection_245k_368k.json (``promote``'s validation tables) and writes
run_1.2M/saturation_by_checkpoint.png.
Usage: python analysis/pushes/recovery_timing/plot_saturation.py
"""
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

here = Path(__file__).resolve().parent / "run_1.2M"
table = sorted((row for name in ("selection_245k_368k.json", "selection.json")
                for row in json.loads((here / name).read_text())["checkpoints"]),
               key=lambda row: row["env_steps"])
fig, ax = plt.subplots(figsize=(7, 4.6))
for seed, style in ((2000, "o-"), (1000, "^:")):
    quality = json.loads((here / f"gait_quality_by_checkpoint_seed{seed}.json").read_text())
    quality = quality["policies"]
    ax.plot([int(label[1:]) for label in quality],
            [100 * m["torque_saturated_fraction"] for m in quality.values()], style,
            label=f"servo saturated, % of samples (gait_quality, 10 s, seed {seed})")
ax.plot([r["env_steps"] for r in table], [100 * r["survived_fraction"] for r in table], "s--",
        label="25 s under the schedule to 100 N, % of 10 (validation seeds 2000-2009)")
ax.axhline(5, color="k", lw=0.8, ls=":", label="FERL gait: saturated < 5 %")
ax.set_xlabel("env steps (after the warm start)")
ax.set_ylabel("%")
ax.set_title("Step-timing push-recovery run: servo saturation grows with training")
ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=1)

fig.savefig(here / "saturation_by_checkpoint.png", dpi=120, bbox_inches="tight")
print(f"wrote {here / 'saturation_by_checkpoint.png'}")
