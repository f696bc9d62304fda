"""``python -m drake_ferl.optimize_gait``: reference-gait parameters chosen by optimisation.

Three modes (the search itself is the library ``drake_ferl.gait_search``):

- ``--speed V``: the gait with the most balance and torque margin at nominal speed V (m/s) that
  passes every check of the feasibility pass; ``--out FILE.yaml`` writes it as a GaitConfig
  that ``play``, ``train``, ``evaluate`` and ``feasibility`` take with ``--gait``.
- ``--speeds V1 V2 ...``: the same at each speed (each warm-started from the slower ones);
  ``--out-dir DIR`` writes each feasible gait, the table (``speeds.md``), the JSON and a plot of
  the margins against speed (``margins_vs_speed.png``).
- ``--max-speed``: bisection over ``--speed-range`` for the fastest speed with a feasible gait,
  then that speed's best gait.

Exit status: 0 when a feasible gait was found, 1 when the speed is infeasible (the message
names the best margins found), 2 on bad input.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import shlex
import sys
from collections.abc import Sequence
from pathlib import Path

import yaml

from drake_ferl.cli import UsageError, describe, run_main, write_json
from drake_ferl.config import GaitConfig
from drake_ferl.config_io import atomic_write_text, load_config, to_dict
from drake_ferl.figures import save_png
from drake_ferl.gait_search import (
    FREE_PARAMETERS,
    GaitBounds,
    OptimizationResult,
    SearchSettings,
    SpeedSearch,
    fastest_feasible,
    optimize_at_speed,
    optimize_speeds,
)
from drake_ferl.walk_alone import DEFAULT_SECONDS as WALK_SECONDS
from drake_ferl.walk_alone import DEFAULT_SEEDS as WALK_SEEDS

PROG = "python -m drake_ferl.optimize_gait"


@dataclasses.dataclass(frozen=True)
class SpeedRange:
    """Defaults of ``--max-speed``: the bracket searched and the bisection's tolerance."""

    low: float = 0.05  # m/s; must be feasible
    high: float = 0.5  # m/s; twice the fastest reference that walked alone in design.md 5
    tol: float = 0.005  # m/s


# --- outputs ---------------------------------------------------------------------------------

def gait_yaml(result: OptimizationResult, command: str) -> str:
    """The optimised gait as GaitConfig YAML, with a comment saying where it came from."""
    checks = result.report.checks
    header = [
        f"# Optimised by: {command}",
        f"# nominal speed {result.config.nominal_speed:.4f} m/s; "
        f"{'feasible' if result.feasible else 'INFEASIBLE'} by python -m drake_ferl.feasibility "
        f"({result.settings.verify_samples} samples per cycle)",
        f"# margins: balance {checks['balance'].worst_margin:.2f} mm, torque "
        f"{checks['effort'].worst_margin:.3f} N m, joint rates {checks['joint_rates'].worst_margin:.2f}"
        f" rad/s, reach {checks['reach'].worst_margin:.1f} mm, joint limits "
        f"{checks['kinematics'].worst_margin:.3f} rad, normal force {checks['contact'].worst_margin:.2f} N",
    ]
    return "\n".join(header) + "\n" + yaml.safe_dump(to_dict(result.config), sort_keys=False)


def print_result(result: OptimizationResult) -> None:
    """The verdict, the chosen parameters, the feasibility report and the optimiser's work."""
    c, s = result.config, result.settings
    print(result.message)
    names = ("step_length", *s.free)
    print("parameters: " + ", ".join(f"{n} {getattr(c, n):g}" for n in names))
    print(result.report.summary())
    starts = sum(1 for p in result.phases if p.phase == 1)
    print(f"objective {result.objective:.4f} (start: the base gait at this speed, "
          f"{result.start_objective:.4f}, {'feasible' if result.start_feasible else 'infeasible'}); "
          f"worst normalised margin {result.worst_margin:.4f}; COBYLA from {starts} starts, "
          f"{result.evaluations} gait evaluations in {result.seconds:.1f} s")


SPEED_TABLE_COLUMNS = ("speed m/s", "feasible", "period s", "step m", "lift m", "width m", "crouch m",
                 "stance_x m", "sway m", "sway phase rad", "double support", "balance mm",
                 "torque N m", "joint rates rad/s", "reach mm", "joint limits rad", "normal force N",
                 "friction needed", "objective", "evaluations", "seconds")


def _margin_text(result: OptimizationResult, name: str, digits: int) -> str:
    value = result.report.checks[name].worst_margin
    return "n/a" if value is None else f"{value:.{digits}f}"


def speed_table_rows(results: Sequence[OptimizationResult]) -> list[list[str]]:
    """One row of ``SPEED_TABLE_COLUMNS`` per result."""
    rows = []
    for r in results:
        c = r.config
        friction = r.report.checks["contact"].extra.get("max_friction_ratio")

        def margin(name: str, digits: int, r: OptimizationResult = r) -> str:
            return _margin_text(r, name, digits)

        rows.append([f"{r.speed:g}", "yes" if r.feasible else "**no**", f"{c.period:.3f}",
                     f"{c.step_length:.4f}", f"{c.step_height:.4f}", f"{c.stance_width:.4f}",
                     f"{c.stance_height:.4f}", f"{c.stance_x:.4f}", f"{c.sway_amplitude:.4f}",
                     f"{c.sway_phase:.3f}", f"{c.double_support_ratio:.3f}", margin("balance", 1),
                     margin("effort", 3), margin("joint_rates", 2), margin("reach", 1),
                     margin("kinematics", 3), margin("contact", 2),
                     "n/a" if friction is None else f"{friction:.2f}", f"{r.objective:.3f}",
                     str(r.evaluations), f"{r.seconds:.0f}"])
    return rows


def speed_table(results: Sequence[OptimizationResult]) -> str:
    """A markdown table: per speed, the chosen gait and its margins (the best found if none
    is feasible)."""
    lines = ["| " + " | ".join(SPEED_TABLE_COLUMNS) + " |", "|" + "---|" * len(SPEED_TABLE_COLUMNS)]
    lines += ["| " + " | ".join(row) + " |" for row in speed_table_rows(results)]
    return "\n".join(lines) + "\n"


def plot_margins_vs_speed(results: Sequence[OptimizationResult], path: str | Path) -> None:
    """Margins (balance, torque, joint rates, friction) and the chosen timing against speed."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    v = [r.speed for r in results]
    feasible = [r.feasible for r in results]

    def series(fn):
        return [fn(r) for r in results]

    def margin(name):
        return series(lambda r: r.report.checks[name].worst_margin if r.report.checks[name].evaluated
                      else math.nan)

    panels = [
        ("balance", "ZMP margin to the support polygon [mm]", margin("balance")),
        ("effort", "torque margin to 1.373 N m [N m]", margin("effort")),
        ("joint_rates", "joint-rate margin to 7.48 rad/s [rad/s]", margin("joint_rates")),
        ("friction", "friction needed (sole mu 0.9)",
         series(lambda r: r.report.checks["contact"].extra.get("max_friction_ratio", math.nan))),
    ]
    fig, axes = plt.subplots(3, 2, figsize=(10, 10), sharex=True)
    for ax, (_, label, y) in zip(axes.ravel()[:4], panels, strict=True):
        ax.plot(v, y, "-", color="0.6", lw=1)
        for vi, yi, ok in zip(v, y, feasible, strict=True):
            ax.plot(vi, yi, "o", color="C0" if ok else "C3", mfc="C0" if ok else "none")
        ax.axhline(0.9 if "friction" in label else 0.0, color="r", lw=1)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    ax = axes[2, 0]
    ax.plot(v, series(lambda r: r.config.period), "o-", label="period [s]")
    ax.plot(v, series(lambda r: r.config.double_support_ratio), "s-", label="double support ratio")
    ax.plot(v, series(lambda r: r.config.sway_phase), "^-", label="sway phase [rad]")
    ax.set_ylabel("chosen timing")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    ax = axes[2, 1]
    for name, marker in (("step_length", "o"), ("step_height", "s"), ("sway_amplitude", "^"),
                         ("stance_width", "v"), ("stance_x", "d")):
        ax.plot(v, series(lambda r, n=name: 1e3 * getattr(r.config, n)), f"{marker}-", label=name)
    ax.set_ylabel("chosen lengths [mm]")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    for ax in axes[2]:
        ax.set_xlabel("requested nominal speed [m/s]")
    fig.suptitle("Optimised reference gaits: margins traded for speed\n(filled: feasible by every "
                 "check; open red: infeasible, the best found)")
    fig.tight_layout()
    save_png(fig, path)


# --- command line ----------------------------------------------------------------------------

def _parser() -> argparse.ArgumentParser:
    d, r = SearchSettings(), SpeedRange()
    p = argparse.ArgumentParser(prog=PROG, description=describe(__doc__).split(": ", 1)[1])
    mode = p.add_mutually_exclusive_group(required=True)
    mode.add_argument("--speed", type=float, help="requested nominal speed (m/s)")
    mode.add_argument("--speeds", type=float, nargs="+", metavar="V",
                      help="several speeds (m/s), each optimised in turn")
    mode.add_argument("--max-speed", action="store_true",
                      help="find the fastest speed in --speed-range with a feasible gait")
    p.add_argument("--speed-range", type=float, nargs=2, metavar=("LOW", "HIGH"),
                   help=f"bracket of --max-speed (default {r.low} {r.high} m/s)")
    p.add_argument("--speed-tol", type=float, help=f"bisection tolerance (default {r.tol} m/s)")
    p.add_argument("--base", type=Path, metavar="FILE.yaml",
                   help="gait whose parameters that are not free are kept, and the reference "
                        "start (default: the GaitConfig defaults)")
    p.add_argument("--free", nargs="+", metavar="NAME", help="parameters to choose (default: "
                   f"{' '.join(FREE_PARAMETERS)})")
    p.add_argument("--starts", type=int, help=f"COBYLA starts (default {d.starts})")
    p.add_argument("--screen", type=int, help=f"random points screened for starts (default {d.screen})")
    p.add_argument("--seed", type=int, help=f"seed of the random points (default {d.seed})")
    p.add_argument("--samples", type=int, help=f"samples per cycle in the search (default {d.samples})")
    p.add_argument("--verify-samples", type=int,
                   help=f"samples per cycle of the final check (default {d.verify_samples})")
    p.add_argument("--max-evals", type=int, help=f"evaluations per COBYLA run (default {d.max_evals})")
    p.add_argument("--bound", nargs=3, action="append", metavar=("NAME", "LOW", "HIGH"),
                   help="replace one parameter's search interval (repeatable; defaults: "
                        "gait_search.GaitBounds)")
    p.add_argument("--no-friction", action="store_true",
                   help="do not require the needed friction ratio to stay under the sole's mu")
    p.add_argument("--out", type=Path, metavar="FILE.yaml", help="write the optimised gait "
                   "(--speed, --max-speed; only when feasible)")
    p.add_argument("--out-dir", type=Path, metavar="DIR", help="--speeds: write each feasible "
                   "gait, speeds.md, speeds.json and margins_vs_speed.png here")
    p.add_argument("--json", type=Path, metavar="FILE", help="write the result(s) as JSON")
    p.add_argument("--walk-seconds", type=float, default=WALK_SECONDS,
                   help="--speed and --max-speed: then play the chosen gait alone (w = 0) this "
                        f"long from each of --walk-seeds seeds, the feasibility pass's "
                        f"walks_alone check (default {WALK_SECONDS:g}; 0 skips it)")
    p.add_argument("--walk-seeds", type=int, default=len(WALK_SEEDS),
                   help=f"rollouts of that check (default {len(WALK_SEEDS)})")
    p.add_argument("--mujoco-walk", action="store_true",
                   help="that check in MuJoCo too (feasibility's walks_alone_mujoco): the gait "
                        "walks only when it walks in both simulators")
    return p


def _bounds(given: list[list[str]] | None) -> GaitBounds:
    """GaitBounds with the intervals of ``--bound NAME LOW HIGH`` replaced."""
    changes = {}
    for name, low, high in given or ():
        if name not in FREE_PARAMETERS:
            raise UsageError(f"--bound: unknown parameter {name!r} (known: {', '.join(FREE_PARAMETERS)})")
        try:
            interval = (float(low), float(high))
        except ValueError:
            raise UsageError(f"--bound {name}: LOW and HIGH must be numbers, got {low!r} {high!r}") from None
        if not all(math.isfinite(x) for x in interval):
            raise UsageError(f"--bound {name}: LOW and HIGH must be finite, got {low} {high}")
        changes[name] = interval
    return dataclasses.replace(GaitBounds(), **changes)


def _settings(args: argparse.Namespace) -> SearchSettings:
    changes = {"bounds": _bounds(args.bound),"starts": args.starts, "screen": args.screen, "seed": args.seed,
               "samples": args.samples, "verify_samples": args.verify_samples,
               "max_evals": args.max_evals,
               "free": tuple(args.free) if args.free else None,
               "friction": False if args.no_friction else None}
    return dataclasses.replace(SearchSettings(), **{k: v for k, v in changes.items() if v is not None})


def _check_speed(flag: str, value: float) -> None:
    if not (math.isfinite(value) and value > 0):
        raise UsageError(f"{flag} must be a finite speed > 0 m/s, got {value}")


def _main(args: argparse.Namespace) -> int:
    command = " ".join([PROG, *map(shlex.quote, args.argv)])
    if args.speed is not None:
        _check_speed("--speed", args.speed)
    for v in args.speeds or ():
        _check_speed("--speeds", v)
    if args.out_dir and not args.speeds:
        raise UsageError("--out-dir goes with --speeds (use --out FILE.yaml with --speed)")
    if args.out and args.speeds:
        raise UsageError("--out goes with --speed or --max-speed (use --out-dir with --speeds)")
    if (args.speed_range or args.speed_tol is not None) and not args.max_speed:
        raise UsageError("--speed-range and --speed-tol go with --max-speed")
    if args.out and args.out.suffix not in (".yaml", ".yml"):
        raise UsageError(f"--out must name a .yaml file, got {args.out}")
    if args.walk_seconds < 0 or args.walk_seeds < 1:
        raise UsageError(f"--walk-seconds must be >= 0 and --walk-seeds >= 1, got "
                         f"{args.walk_seconds} and {args.walk_seeds}")
    if args.mujoco_walk and args.walk_seconds == 0:
        raise UsageError("--mujoco-walk plays the walking check in MuJoCo too: it needs "
                         "--walk-seconds > 0")
    settings = _settings(args)
    base = load_config(GaitConfig, args.base) if args.base else GaitConfig()
    from drake_ferl.whole_body import whole_body_model

    model = whole_body_model()
    if args.speed is not None:
        result = optimize_at_speed(args.speed, base, settings, model=model)
        print_result(result)
        walks = _walk_check(args, result)
        _write_single(args, result, command, extra={"mode": "speed", "command": command,
                                                    **walks})
        return 0 if result.feasible and walks.get("walks", True) else 1
    if args.speeds:
        return _speeds(args, base, settings, model, command)
    return _max_speed(args, base, settings, model, command)


def _write_single(args: argparse.Namespace, result: OptimizationResult, command: str,
                  extra: dict) -> None:
    if args.out:
        if result.feasible:
            atomic_write_text(args.out, gait_yaml(result, command))
            print(f"wrote {args.out}")
        else:
            print(f"not writing {args.out}: the gait is infeasible")
    if args.json:
        write_json(args.json, {**extra, **result.to_dict()})
        print(f"wrote {args.json}")


def _progress(result: OptimizationResult) -> None:
    print(f"  {result.speed:.4f} m/s: {result.message} [{result.evaluations} evaluations, "
          f"{result.seconds:.0f} s]", flush=True)


def _speeds(args, base, settings, model, command) -> int:
    print(f"optimising at {len(args.speeds)} speeds")
    results = optimize_speeds(args.speeds, base, settings, model=model, progress=_progress)
    table = speed_table(results)
    print(table)
    data = {"mode": "speeds", "command": command, "speeds": [r.speed for r in results],
            "feasible": [r.feasible for r in results],
            "fastest_feasible": max((r.speed for r in results if r.feasible), default=None),
            "results": [r.to_dict() for r in results]}
    if args.out_dir:
        for r in results:
            if r.feasible:
                path = args.out_dir / f"gait_v{r.speed:.3f}.yaml"
                atomic_write_text(path, gait_yaml(r, command))
                print(f"wrote {path}")
        atomic_write_text(args.out_dir / "speeds.md", f"`{command}`\n\n{table}")
        write_json(args.out_dir / "speeds.json", data)
        plot_margins_vs_speed(results, args.out_dir / "margins_vs_speed.png")
        print(f"wrote {args.out_dir / 'speeds.md'}, speeds.json and margins_vs_speed.png")
    if args.json:
        write_json(args.json, data)
        print(f"wrote {args.json}")
    fastest = data["fastest_feasible"]
    print(f"fastest feasible speed of these: {fastest} m/s" if fastest is not None
          else "infeasible: none of these speeds has a feasible gait")
    return 0 if fastest is not None else 1


def _max_speed(args, base, settings, model, command) -> int:
    d = SpeedRange()
    low, high = args.speed_range or (d.low, d.high)
    tol = d.tol if args.speed_tol is None else args.speed_tol
    _check_speed("--speed-range", low)
    _check_speed("--speed-range", high)
    if not low < high:
        raise UsageError(f"--speed-range needs LOW < HIGH, got {low} {high}")
    if not (math.isfinite(tol) and tol > 0):
        raise UsageError(f"--speed-tol must be > 0 m/s, got {tol}")
    print(f"bisection for the fastest feasible speed in [{low:g}, {high:g}] m/s (tolerance {tol:g})")
    search: SpeedSearch = fastest_feasible(low, high, tol, base, settings, model=model,
                                           progress=_progress)
    tried = [{"speed": v, "feasible": ok,  # None: every gait found there was out of reach
              "worst_normalized_margin": w if math.isfinite(w) else None}
             for v, ok, w in search.tried]
    extra = {"mode": "max_speed", "command": command, "speed_range": [low, high], "tolerance": tol,
             "first_infeasible": search.first_infeasible, "tried": tried}
    if search.fastest is None:
        print(f"infeasible: even {low:g} m/s has no feasible gait within the bounds "
              f"(worst normalised margin {search.tried[0][2]:.3f})")
        if args.json:
            write_json(args.json, {**extra, "fastest_feasible": None})
            print(f"wrote {args.json}")
        return 1
    print_result(search.fastest)
    above = (f"; {search.first_infeasible:.4f} m/s was infeasible" if search.first_infeasible
             else f" (the top of the bracket, {high:g} m/s, is feasible)")
    print(f"fastest feasible speed: {search.fastest.speed:.4f} m/s{above}")
    walks = _walk_check(args, search.fastest)
    _write_single(args, search.fastest, command,
                  extra={**extra, "fastest_feasible": search.fastest.speed, **walks})
    return 0 if search.fastest.feasible and walks.get("walks", True) else 1


def _walk_check(args: argparse.Namespace, result: OptimizationResult) -> dict:
    """The simulated walks_alone check on a feasible result (the seven nominal checks judge the
    planned motion only: the first optimised gaits passed them and fell within 2 s alone)."""
    if args.walk_seconds == 0 or not result.feasible:
        return {}
    from drake_ferl.walk_alone_mujoco import walking_checks

    found = {}
    for walk in walking_checks(args.mujoco_walk):
        check = walk.run(result.config, args.walk_seconds, tuple(range(args.walk_seeds)))
        x = check.extra
        print(f"{check.name}: {'PASS' if check.feasible else 'FAIL'} - {x['survived']} of "
              f"{x['rollouts']} rollouts of {x['seconds']:g} s stay up ({check.where})")
        found[check.name] = check
    walks = all(check.feasible for check in found.values())
    if not walks:
        print("the gait passes the nominal checks but falls when played alone (w = 0)")
    return {"walks": walks, **{name: check.to_dict() for name, check in found.items()}}


def main(argv: list[str] | None = None) -> int:
    parser = _parser()
    return run_main(_main, parser, argv)


if __name__ == "__main__":
    sys.exit(main())
