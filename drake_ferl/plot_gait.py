"""``python -m drake_ferl.plot_gait``: the reference gait's curves (the paper's Figure 4).

Plots the ankle targets of both feet in the trunk frame (x forward, y lateral, z height),
the trunk sway, and the resulting joint references over two cycles after the start-up ramp.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from drake_ferl.cli import describe, run_main
from drake_ferl.config import GaitConfig
from drake_ferl.config_io import load_config
from drake_ferl.figures import save_png
from drake_ferl.gait import SinusoidalGait
from drake_ferl.robot import load_robot


def plot(gait: SinusoidalGait, cycles: int = 2):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    c = gait.config
    t0 = gait.sample_cycle(1)[0]
    t = t0 + np.linspace(0.0, cycles * c.period, 400 * cycles)
    paths = gait.foot_paths(t)
    q = gait.joint_reference(t)
    tau = t - t0
    fig, axes = plt.subplots(5, 1, figsize=(8, 11), sharex=True)
    labels = ("foot x (forward) [m]", "foot y (lateral) [m]", "foot z (height) [m]")
    for i, (ax, label) in enumerate(zip(axes[:3], labels, strict=True)):
        ax.plot(tau, paths.left[:, i], label="left ankle")
        ax.plot(tau, paths.right[:, i], label="right ankle", linestyle="--")
        ax.set_ylabel(label)
    axes[0].legend(loc="upper right")
    axes[3].plot(tau, paths.sway * 1e3, color="k")
    axes[3].set_ylabel("trunk sway [mm]\n(+ = over left foot)")
    for i, name in enumerate(gait.robot.joint_names[:5]):
        axes[4].plot(tau, np.degrees(q[:, i]), label=name.removeprefix("left_"))
    axes[4].set_ylabel("left-leg q_ref [deg]")
    axes[4].legend(loc="upper right", fontsize=7, ncol=3)
    axes[4].set_xlabel("time in the gait [s]")
    half, double = c.period / 2, c.double_support_time
    for ax in axes:
        for k in range(2 * cycles):
            ax.axvspan(k * half, k * half + double, color="0.9", zorder=0)
        ax.grid(alpha=0.3)
    fig.suptitle(f"Sinusoidal reference gait (trunk frame): period {c.period} s, step "
                 f"{c.step_length} m, lift {c.step_height} m, sway {c.sway_amplitude} m\n"
                 "grey: double support")
    fig.tight_layout()
    return fig


def _main(args: argparse.Namespace) -> int:
    config = load_config(GaitConfig, args.gait) if args.gait else GaitConfig()
    fig = plot(SinusoidalGait(config, load_robot()))
    save_png(fig, args.out)
    print(f"wrote {args.out}")
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m drake_ferl.plot_gait",
                                     description=describe(__doc__))
    parser.add_argument("--out", type=Path, default=Path("analysis/figure4_reference_gait.png"))
    parser.add_argument("--gait", type=Path, metavar="FILE.yaml", help="gait parameters")
    return run_main(_main, parser, argv)


if __name__ == "__main__":
    sys.exit(main())
