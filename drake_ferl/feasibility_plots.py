"""The feasibility report's figures: ZMP against the support polygon, joint torques against
their limits, and joint references against their limits and rates, over the sampled cycle."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from drake_ferl.figures import save_png
from drake_ferl.robot import SIDES, RobotModel, load_robot
from drake_ferl.zmp import convex_hull

CYCLE_TIME_LABEL = "time in the cycle [s] (grey: double support; 0 = left touchdown)"

if TYPE_CHECKING:  # feasibility imports this module to plot its report
    from drake_ferl.feasibility import FeasibilityReport


def plot_report(report: FeasibilityReport, out_dir: str | Path) -> list[Path]:
    """Write zmp.png (ZMP against the support polygon), torque.png (torques against the
    limit, and the normal forces) and kinematics.png (joint angles and rates against their
    limits) into ``out_dir``. Returns the files written."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir = Path(out_dir)
    tr, c = report.trace, report.config
    robot = report.robot if report.robot is not None else load_robot()
    title = (f"period {c.period} s, step {c.step_length} m, lift {c.step_height} m, "
             f"sway {c.sway_amplitude} m")
    figures = {}
    if tr.zmp is not None:
        figures["zmp.png"] = _plot_zmp(plt, report, title)
        figures["torque.png"] = _plot_torque(plt, report, robot, title)
    figures["kinematics.png"] = _plot_kinematics(plt, report, robot, title)
    written = []
    for name, fig in figures.items():
        path = out_dir / name
        save_png(fig, path)
        written.append(path)
    return written


def _finish_time_axes(axes, report: FeasibilityReport):
    """Shade the double supports and grid every axis of a figure over the cycle; label the
    bottom one's time axis. Returns the figure, laid out."""
    for ax in axes:
        _shade_phases(ax, report)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel(CYCLE_TIME_LABEL)
    fig = axes[-1].figure
    fig.tight_layout()
    return fig


def _shade_phases(ax, report: FeasibilityReport) -> None:
    tr = report.trace
    both = tr.stance.all(axis=1).astype(int)
    edges = np.flatnonzero(np.diff(np.concatenate([[0], both, [0]])))
    dt = report.config.period / report.samples
    for a, b in zip(edges[::2], edges[1::2], strict=True):
        ax.axvspan(tr.time[a], tr.time[b - 1] + dt, color="0.92", zorder=0)


def _plot_zmp(plt, report: FeasibilityReport, title: str):
    tr = report.trace
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(9, 9), gridspec_kw={"height_ratios": [3, 2]})
    drawn = set()
    for i in range(report.samples):
        for k in np.flatnonzero(tr.stance[i]):
            key = tuple(np.round(tr.sole_points[i, k, :, :2].ravel(), 5))
            if key in drawn:
                continue
            drawn.add(key)
            hull = convex_hull(tr.sole_points[i, k, :, :2])
            top.fill(*np.append(hull, hull[:1], axis=0).T, color=("C0" if k == 0 else "C3"),
                     alpha=0.15, lw=1)
    top.plot(tr.zmp[:, 0], tr.zmp[:, 1], "k-", lw=1.5, label="ZMP (multibody)")
    top.plot(tr.zmp_cart_table[:, 0], tr.zmp_cart_table[:, 1], "--", color="0.4", lw=1,
             label="ZMP (cart-table)")
    top.plot(tr.com[:, 0], tr.com[:, 1], ":", color="C2", lw=1.5, label="CoM ground projection")
    i = int(np.nanargmin(tr.balance_margin))
    top.plot(*(tr.zmp if report.zmp_model == "multibody" else tr.zmp_cart_table)[i], "rx", ms=10,
             mew=2, label=f"worst: {1e3 * tr.balance_margin[i]:.1f} mm at {tr.time[i]:.3f} s")
    top.set_aspect("equal")
    top.set_xlabel("world x (forward) [m]")
    top.set_ylabel("world y (left) [m]")
    top.legend(loc="upper left", fontsize=8)
    top.set_title(f"ZMP against the soles on the ground (blue: left, red: right)\n{title}")
    bottom.plot(tr.time, 1e3 * tr.balance_margin, "k-",
                label=f"margin of the {report.zmp_model.replace('_', '-')} ZMP")
    bottom.axhline(0.0, color="r", lw=1)
    bottom.set_ylabel("ZMP margin to the support\npolygon's edge [mm] (+ inside)")
    bottom.legend(loc="lower right", fontsize=8)
    _finish_time_axes([bottom], report)
    return fig


def _plot_torque(plt, report: FeasibilityReport, robot: RobotModel, title: str):
    tr = report.trace
    fig, axes = plt.subplots(3, 1, figsize=(9, 10), sharex=True)
    for ax, side in zip(axes[:2], SIDES, strict=True):
        cols = robot.leg_slice(side)
        for j in range(cols.start, cols.stop):
            ax.plot(tr.time, tr.torque[:, j], label=robot.joint_names[j].removeprefix(f"{side}_"))
        limit = robot.effort_limit[cols].min()
        for sign in (-1, 1):
            ax.axhline(sign * limit, color="r", lw=1)
        ax.set_ylabel(f"{side} leg torque [N m]")
        ax.legend(loc="upper right", fontsize=7, ncol=3)
        ax.set_ylim(-1.15 * max(limit, np.abs(tr.torque).max()), 1.15 * max(limit, np.abs(tr.torque).max()))
    axes[0].set_title(f"Inverse-dynamics joint torques against the servo limit (red)\n{title}")
    for k, side in enumerate(SIDES):
        axes[2].plot(tr.time, tr.normal_force[:, k], label=f"{side} sole")
    axes[2].plot(tr.time, tr.normal_force.sum(axis=1), "k--", lw=1, label="total")
    axes[2].axhline(0.0, color="r", lw=1)
    axes[2].set_ylabel("normal force [N]")
    axes[2].legend(loc="upper right", fontsize=8)
    return _finish_time_axes(axes, report)


def _plot_kinematics(plt, report: FeasibilityReport, robot: RobotModel, title: str):
    tr = report.trace
    fig, axes = plt.subplots(2, 1, figsize=(9, 8), sharex=True)
    for j in range(5):  # the left leg; the right is its mirror half a cycle later
        line, = axes[0].plot(tr.time, np.degrees(tr.q[:, j]),
                             label=robot.joint_names[j].removeprefix("left_"))
        for bound in (robot.lower[j], robot.upper[j]):
            axes[0].axhline(np.degrees(bound), color=line.get_color(), lw=0.8, ls=":")
        if tr.qdot is not None:
            axes[1].plot(tr.time, tr.qdot[:, j], color=line.get_color())
    axes[0].set_ylabel("left-leg q_ref [deg]\n(dotted: joint limits)")
    axes[0].legend(loc="upper right", fontsize=7, ncol=3)
    axes[0].set_title(f"Joint references and rates against the SDF limits\n{title}")
    for sign in (-1, 1):
        axes[1].axhline(sign * robot.velocity_limit.min(), color="r", lw=1)
    axes[1].set_ylabel("left-leg qdot_ref [rad/s]\n(red: velocity limit)")
    return _finish_time_axes(axes, report)


# --- command line ----------------------------------------------------------------------------
