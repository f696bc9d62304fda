"""The summary of the records (survival with Wilson 95 % intervals, binned) and its plots."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from drake_ferl.figures import save_png
from drake_ferl.montecarlo.settings import MonteCarloConfig
from drake_ferl.statistics import WILSON_Z, logistic_survival_fit, survival_summary

IMPULSE_PLOT = "survival_vs_impulse.png"
PHASE_DIRECTION_PLOT = "survival_vs_phase_direction.png"


def _stats(records: list[dict]) -> dict:
    return survival_summary(sum(1 for r in records if r["survived"]), len(records))


def _binned(records: list[dict], key: str, lo: float, hi: float, bins: int) -> list[dict]:
    edges = np.linspace(lo, hi, bins + 1)
    groups: list[list[dict]] = [[] for _ in range(bins)]
    for r in records:
        k = 0 if hi <= lo else int((r[key] - lo) / (hi - lo) * bins)
        groups[min(max(k, 0), bins - 1)].append(r)
    return [{"lo": float(edges[k]), "hi": float(edges[k + 1]), **_stats(g)}
            for k, g in enumerate(groups)]


def summarize(records: list[dict], settings: MonteCarloConfig) -> dict:
    """Survival per policy (in order of first appearance), overall and binned."""
    labels = list(dict.fromkeys(r["policy"] for r in records))
    lo, hi = settings.impulse_range
    policies = {}
    for label in labels:
        mine = [r for r in records if r["policy"] == label]
        ok = [r for r in mine if r["simulator_error"] is None]
        recovered = [r["recover_time"] for r in ok if r["recover_time"] is not None]
        survivors = [r for r in ok if r["survived"]]
        policies[label] = {
            "run_dir": mine[0]["run_dir"],
            "trials": len(mine),
            "simulator_errors": len(mine) - len(ok),
            "survival": _stats(ok),
            "mean_recover_time": float(np.mean(recovered)) if recovered else None,
            "recovered": len(recovered),
            "mean_distance_x_survivors": (float(np.mean([r["distance_x"] for r in survivors]))
                                          if survivors else None),
            "by_impulse": _binned(ok, "impulse", lo, hi, settings.impulse_bins),
            "impulse_fit": logistic_survival_fit([r["impulse"] for r in ok],
                                                 [bool(r["survived"]) for r in ok]),
            "by_direction": {d: _stats([r for r in ok if r["direction"] == d])
                             for d in settings.directions},
            "by_phase": _binned(ok, "phase", 0.0, 1.0, settings.phase_bins),
        }
    return {"settings": dataclasses.asdict(settings), "wilson_z": WILSON_Z,
            "binned_on": "the primary push (impulse = magnitude * duration)",
            "policies": policies}


BOUND_OF_DIRECTIONS = {("x+", "x-"): "forward", ("x+",): "forward", ("x-",): "backward",
                       ("y+", "y-"): "sideways", ("y+",): "sideways", ("y-",): "sideways"}


def fractions_of_bound(summary: dict) -> dict:
    """Per policy: the fitted impulse of 50 % and of 90 % survival as fractions of the ankle-
    alone and one-step bounds (``push_bounds``), when the pushes are all forward/backward or
    all sideways (forward and backward together are held to the smaller, forward bound)."""
    directions = tuple(sorted(summary["settings"]["directions"]))
    kind = BOUND_OF_DIRECTIONS.get(directions)
    bounds = summary.get("push_bounds")
    if kind is None or not bounds:
        return {}
    impulse = bounds["bounds"][kind]["impulse_Ns"]
    out = {}
    for label, s in summary["policies"].items():
        fit = s.get("impulse_fit")
        if fit is not None:
            out[label] = {"bound": kind, **{f"{level}_over_{steps}": fit[level] / impulse[key]
                                            for level in ("x50", "x90")
                                            for steps, key in (("ankle", "0"), ("one_step", "1"))}}
    return out


DIRECTION_BOUND = {"x+": "forward", "x-": "backward", "y+": "sideways", "y-": "sideways"}
IDEAL_LEVELS = (("ankle", "0"), ("one_step", "1"), ("two_steps", "2"), ("any_steps", "inf"))


def ideal_survival(records: list[dict], bounds: dict | None) -> dict:
    """What an ideal controller of each kind (``push_bounds``: the ankle alone, one step, two,
    any number) survives of these same trials: the fraction whose push is within the bound of
    its own direction (forward, backward, sideways). Every policy runs the same trials, so
    each trial counts once; {} unless every trial is one horizontal push."""
    trials = list({r["index"]: r for r in records}.values())
    if (not bounds or not trials
            or any(r["direction"] not in DIRECTION_BOUND or len(r["pushes"]) != 1 for r in trials)):
        return {}
    out: dict = {"trials": len(trials)}
    for name, key in IDEAL_LEVELS:
        within = [r["impulse"] <= bounds["bounds"][DIRECTION_BOUND[r["direction"]]]["impulse_Ns"][key]
                  for r in trials]
        out[name] = float(np.mean(within))
    return out


def _errorbars(ax, x: np.ndarray, rows: list[dict], label: str, **style) -> None:
    keep = [k for k, r in enumerate(rows) if r["n"] > 0]
    if not keep:
        return
    p = np.array([rows[k]["p"] for k in keep])
    lo = np.array([rows[k]["ci95"][0] for k in keep])
    hi = np.array([rows[k]["ci95"][1] for k in keep])
    yerr = [np.maximum(p - lo, 0.0), np.maximum(hi - p, 0.0)]
    ax.errorbar(np.asarray(x)[keep], p, yerr=yerr, capsize=3, label=label, **style)


def _draw_bounds(ax, bounds: dict | None) -> None:
    """The capture-point bounds (``push_bounds``) of an ideal controller, as vertical lines:
    horizontal pushes above them cannot be recovered with the ankle alone or with one step."""
    if not bounds:
        return
    for name, style in (("forward", "--"), ("sideways", ":")):
        impulse = bounds["bounds"][name]["impulse_Ns"]
        for steps, color, words in (("0", "0.55", "ankle alone"), ("1", "0.15", "one step")):
            label = "forward/backward" if name == "forward" else name
            ax.axvline(impulse[steps], ls=style, color=color, lw=1.2,
                       label=f"bound, {label}, {words}: {impulse[steps]:.2f} N s")


def write_plots(summary: dict, out: Path) -> list[Path]:
    """Survival against impulse (one figure, every policy) and against phase and direction."""
    from matplotlib.figure import Figure  # Agg canvas, no pyplot state

    policies = summary["policies"]
    count = max(1, len(policies))
    fig = Figure(figsize=(7, 4.5), layout="constrained")
    ax = fig.subplots()
    for k, (label, s) in enumerate(policies.items()):
        bins = s["by_impulse"]
        width = bins[0]["hi"] - bins[0]["lo"]
        centres = np.array([0.5 * (b["lo"] + b["hi"]) for b in bins])
        offset = (k - (count - 1) / 2) * 0.08 * width
        _errorbars(ax, centres + offset, bins, f"{label} (n={s['survival']['n']})", marker="o",
                   color=f"C{k}")
        fit = s.get("impulse_fit")
        if fit is not None:  # the logistic fit, with its 50 % point
            x = np.linspace(bins[0]["lo"], bins[-1]["hi"], 200)
            ax.plot(x, 1.0 / (1.0 + np.exp((x - fit["x50"]) / fit["scale"])), color=f"C{k}",
                    lw=0.8, alpha=0.7)
    _draw_bounds(ax, summary.get("push_bounds"))
    ax.set(xlabel="impulse of the push [N s]", ylabel="survival probability", ylim=(-0.05, 1.05),
           title="Survival against push impulse (Wilson 95 % intervals)")
    ax.grid(alpha=0.3)
    if policies:
        ax.legend(fontsize=8)
    save_png(fig, out / IMPULSE_PLOT)

    fig = Figure(figsize=(11, 4.5), layout="constrained")
    ax_phase, ax_dir = fig.subplots(1, 2)
    directions = summary["settings"]["directions"]
    for k, (label, s) in enumerate(policies.items()):
        shift = (k - (count - 1) / 2)
        bins = s["by_phase"]
        centres = np.array([0.5 * (b["lo"] + b["hi"]) for b in bins])
        _errorbars(ax_phase, centres + shift * 0.01, bins, label, marker="o")
        rows = [s["by_direction"][d] for d in directions]
        _errorbars(ax_dir, np.arange(len(directions)) + shift * 0.12, rows, label, marker="s",
                   linestyle="none")
    ax_phase.set(xlabel="gait phase of the push", ylabel="survival probability", xlim=(0, 1),
                 ylim=(-0.05, 1.05), title="against phase")
    ax_dir.set(xlabel="push direction (world axis)", ylim=(-0.05, 1.05), title="against direction")
    ax_dir.set_xticks(np.arange(len(directions)), directions)
    for a in (ax_phase, ax_dir):
        a.grid(alpha=0.3)
    if policies:
        ax_phase.legend()
    save_png(fig, out / PHASE_DIRECTION_PLOT)
    return [out / IMPULSE_PLOT, out / PHASE_DIRECTION_PLOT]
