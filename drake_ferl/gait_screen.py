"""``python -m drake_ferl.gait_screen``: random gaits screened for ones that are feasible *and* walk.

The optimiser (``optimize_gait``) maximises the nominal margins, and its gaits fell when
played alone. This command instead draws many random gaits in a box, keeps those that pass the
six nominal checks of the feasibility pass, plays the fastest of them alone in the simulator
(the ``walks_alone`` check), and verifies the best walkers at full resolution: 400 samples per
cycle and longer rollouts from more seeds. It is how the default gait was chosen
(analysis/gait_default/README.md).

Stages, all from one ``numpy.random.Generator(seed)``:
1. ``--draws`` gaits uniform in the box (``ScreenBox``; the speed is drawn, and the step length
   follows from it and the period), each checked at ``--samples`` per cycle;
2. the feasible ones, fastest first, played alone for ``--walk-seconds`` from seeds
   0..``--walk-seeds``-1 (the ramp lasts one gait cycle);
3. the ``--verify`` fastest walkers with a balance margin of at least ``--min-balance`` mm,
   rounded to the digits of the YAML, checked at 400 samples and played for 25 s from 5 seeds.
Every field outside the box (the trunk plan, the swing's shape and space, the ZMP plan's
corrections and cycle) comes from ``--base`` (default: the GaitConfig defaults), and
``--trunk-plan`` and ``--swing-ramp`` replace the base's. With ``--capture-step FILE.yaml``
stages 2 and 3 play the capture-step reference (a variant: the gait with its foothold
feedback, ``control.capture_step`` fields from the file) instead of the time-based one. With
``--mujoco-walk`` stages 2 and 3 also play each of Drake's walkers in MuJoCo
(``walks_alone_mujoco``), and a walker must walk in both.
Outputs in ``--out``: ``screen.csv`` (every draw: parameters, verdicts, margins),
``walkers.json`` (stages 2 and 3) and ``best.yaml`` (the fastest verified walker).
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import io
import shlex
import sys
from pathlib import Path

import numpy as np

from drake_ferl.cli import UsageError, describe, run_main, write_json
from drake_ferl.config import TRUNK_PLANS, CaptureStepConfig, GaitConfig
from drake_ferl.config_io import atomic_write_bytes, atomic_write_text, load_config
from drake_ferl.feasibility import DEFAULT_SAMPLES, check_gait
from drake_ferl.feasibility_checks import CHECKS

PROG = "python -m drake_ferl.gait_screen"


@dataclasses.dataclass(frozen=True)
class ScreenBox:
    """Where the random gaits are drawn (the box of the default gait's screen)."""

    period: tuple[float, float] = (0.55, 0.85)
    speed: tuple[float, float] = (0.06, 0.2)  # nominal, m/s
    step_height: tuple[float, float] = (0.012, 0.02)
    stance_width: tuple[float, float] = (0.01, 0.014)
    stance_height: tuple[float, float] = (0.195, 0.215)
    stance_x: tuple[float, float] = (-0.005, 0.02)
    sway_amplitude: tuple[float, float] = (0.012, 0.026)
    double_support_ratio: tuple[float, float] = (0.12, 0.35)
    sway_phase: tuple[float, float] = (0.15, 0.8)

    def __post_init__(self) -> None:
        for field in dataclasses.fields(self):
            low, high = getattr(self, field.name)
            if not (np.isfinite(low) and np.isfinite(high) and low < high):
                raise ValueError(f"box {field.name} needs finite LOW < HIGH, got {low} {high}")


@dataclasses.dataclass(frozen=True)
class ScreenSettings:
    draws: int = 2000
    seed: int = 1
    samples: int = 160  # per cycle, stage 1
    walk_seconds: float = 10.0  # stage 2
    walk_seeds: int = 3
    verify: int = 10  # stage 3: how many walkers
    min_balance: float = 1.5  # mm, stage 3
    verify_seconds: float = 25.0
    verify_seeds: int = 5
    trunk_plan: str | None = None  # GaitConfig.trunk_plan of every draw (None: the base's)
    swing_ramp: float | None = None  # GaitConfig.swing_ramp of every draw (None: the base's)
    mujoco_walk: bool = False  # stages 2 and 3 in MuJoCo too: a walker walks in both simulators

    def __post_init__(self) -> None:
        if self.draws < 1 or self.walk_seeds < 1 or self.verify < 1 or self.verify_seeds < 1:
            raise ValueError(f"--draws, --walk-seeds, --verify and --verify-seeds must be >= 1, "
                             f"got {self.draws}, {self.walk_seeds}, {self.verify}, "
                             f"{self.verify_seeds}")
        if self.trunk_plan is not None and self.trunk_plan not in TRUNK_PLANS:
            raise ValueError(f"--trunk-plan must be one of {', '.join(TRUNK_PLANS)}, got "
                             f"{self.trunk_plan!r}")
        if self.swing_ramp is not None and not 0 < self.swing_ramp <= 0.5:
            raise ValueError(f"--swing-ramp must be in (0, 0.5], got {self.swing_ramp}")
        if self.walk_seconds <= 0 or self.verify_seconds <= 0:
            raise ValueError(f"--walk-seconds and --verify-seconds must be > 0, got "
                             f"{self.walk_seconds} and {self.verify_seconds}")


def draw_gait(rng: np.random.Generator, box: ScreenBox,
              base: GaitConfig | None = None) -> GaitConfig:
    """One gait uniform in the box, its ramp one cycle long, every other field the base's
    (default: the GaitConfig defaults). With the base's ``trunk_plan`` "zmp" the sway fields
    are still drawn (the draws stay those of the same seed) but unused."""
    values = {f.name: float(rng.uniform(*getattr(box, f.name))) for f in dataclasses.fields(box)}
    speed = values.pop("speed")
    values["step_length"] = speed * values["period"] / 2.0
    return dataclasses.replace(base or GaitConfig(), **values, ramp_time=values["period"])


def screen_base(settings: ScreenSettings, base: GaitConfig | None = None) -> GaitConfig:
    """The gait every draw starts from: ``base`` with the settings' trunk plan and swing
    ramp where they are given."""
    base = base or GaitConfig()
    if settings.trunk_plan is not None:
        base = dataclasses.replace(base, trunk_plan=settings.trunk_plan)
    if settings.swing_ramp is not None:
        base = dataclasses.replace(base, swing_ramp=settings.swing_ramp)
    return base


def rounded(config: GaitConfig) -> GaitConfig:
    """The gait with 4 significant digits per number, as it is written to YAML."""
    return GaitConfig(**{k: float(f"{v:.4g}") if isinstance(v, float) else v
                         for k, v in dataclasses.asdict(config).items()})


def screen(box: ScreenBox, settings: ScreenSettings, progress=print,
           base: GaitConfig | None = None, capture_step: CaptureStepConfig | None = None) -> dict:
    """Run the three stages (see the module docstring) on draws from ``base`` (default: the
    GaitConfig defaults), walking with ``capture_step``'s feedback when it is given; returns
    everything they measured."""
    from tqdm import tqdm

    from drake_ferl.walk_alone import WalksAlone, walking_scenario
    from drake_ferl.walk_alone_mujoco import WalksAloneMujoco
    from drake_ferl.whole_body import whole_body_model

    rng = np.random.default_rng(settings.seed)
    model = whole_body_model()
    walking = walking_scenario(capture_step)
    rows = []
    base = screen_base(settings, base)
    for index in tqdm(range(settings.draws), desc="stage 1: nominal checks", unit="gait"):
        config = draw_gait(rng, box, base)
        try:
            report = check_gait(config, model=model, samples=settings.samples)
        except ValueError as error:  # the edge of reach; counted as infeasible
            rows.append({"index": index, "config": config, "feasible": False,
                         "margins": {}, "error": str(error)})
            continue
        rows.append({"index": index, "config": config, "feasible": report.feasible,
                     "margins": {n: report.checks[n].worst_margin for n in CHECKS}})
    feasible = sorted((r for r in rows if r["feasible"]), key=lambda r: -r["config"].nominal_speed)
    progress(f"stage 1: {len(feasible)} of {settings.draws} gaits pass the nominal checks")
    seeds = tuple(range(settings.walk_seeds))
    walkers = []
    for row in tqdm(feasible, desc="stage 2: walks alone", unit="gait"):
        check = WalksAlone().run(row["config"], settings.walk_seconds, seeds, walking)
        row["walks"] = check.feasible
        row["walk_margin_deg"] = check.extra["worst_margin_deg"]
        if check.feasible and settings.mujoco_walk:  # MuJoCo only for Drake's walkers
            row["walks"] = WalksAloneMujoco().run(row["config"], settings.walk_seconds, seeds,
                                                  walking).feasible
        if row["walks"]:
            walkers.append(row)
    where = " in Drake and in MuJoCo" if settings.mujoco_walk else ""
    progress(f"stage 2: {len(walkers)} of them walk {settings.walk_seconds:g} s alone{where} "
             f"from {len(seeds)} seeds")
    chosen = [r for r in walkers if r["margins"]["balance"] >= settings.min_balance]
    verified = []
    for row in tqdm(chosen[:settings.verify], desc="stage 3: verify", unit="gait"):
        config = rounded(row["config"])
        report = check_gait(config, model=model, samples=DEFAULT_SAMPLES)
        verify_seeds = tuple(range(settings.verify_seeds))
        check = WalksAlone().run(config, settings.verify_seconds, verify_seeds, walking)
        mujoco = ({"survived_mujoco": WalksAloneMujoco().run(
            config, settings.verify_seconds, verify_seeds, walking).extra["survived"]}
            if settings.mujoco_walk else {})
        verified.append({"index": row["index"], "gait": dataclasses.asdict(config), **mujoco,
                         "nominal_speed": config.nominal_speed, "feasible": report.feasible,
                         "margins": {n: report.checks[n].worst_margin for n in CHECKS},
                         "survived": check.extra["survived"], "rollouts": check.extra["rollouts"],
                         "walk_margin_deg": check.extra["worst_margin_deg"],
                         "mean_distance_x": check.extra["mean_distance_x"]})
    best = next((v for v in verified if v["feasible"] and v["survived"] == v["rollouts"]
                 and v.get("survived_mujoco", v["rollouts"]) == v["rollouts"]), None)
    return {"rows": rows, "walkers": walkers, "verified": verified, "best": best}


def _csv(rows: list[dict]) -> str:
    fields = [f.name for f in dataclasses.fields(GaitConfig)]
    buffer = io.StringIO()
    writer = csv.writer(buffer)
    writer.writerow(["index", *fields, "nominal_speed", "feasible", *CHECKS, "walks",
                     "walk_margin_deg"])
    for r in rows:
        c = r["config"]
        writer.writerow([r["index"], *(getattr(c, f) for f in fields), c.nominal_speed,
                         r["feasible"], *(r["margins"].get(n, "") for n in CHECKS),
                         r.get("walks", ""), r.get("walk_margin_deg", "")])
    return buffer.getvalue()


def _main(args: argparse.Namespace) -> int:
    try:
        settings = ScreenSettings(**{k: v for k, v in {
            "draws": args.draws, "seed": args.seed, "samples": args.samples,
            "walk_seconds": args.walk_seconds, "walk_seeds": args.walk_seeds,
            "verify": args.verify, "min_balance": args.min_balance,
            "verify_seconds": args.verify_seconds, "verify_seeds": args.verify_seeds,
            "trunk_plan": args.trunk_plan, "swing_ramp": args.swing_ramp,
            "mujoco_walk": args.mujoco_walk or None}.items()
            if v is not None})
        box = dataclasses.replace(ScreenBox(), **{name: (float(lo), float(hi))
                                                  for name, lo, hi in args.box or ()})
        base = None if args.base is None else load_config(GaitConfig, args.base)
        capture = (None if args.capture_step is None
                   else load_config(CaptureStepConfig, args.capture_step))
    except (TypeError, ValueError) as error:
        raise UsageError(str(error)) from None
    result = screen(box, settings, base=base, capture_step=capture)
    out: Path = args.out
    atomic_write_text(out / "screen.csv", _csv(result["rows"]))
    command = " ".join([PROG, *map(shlex.quote, args.argv)])
    write_json(out / "walkers.json", {
        "command": command, "box": dataclasses.asdict(box), "settings": dataclasses.asdict(settings),
        "base": None if base is None else dataclasses.asdict(base),
        "capture_step": None if capture is None else dataclasses.asdict(capture),
        "feasible": sum(r["feasible"] for r in result["rows"]),
        "walkers": [{"index": r["index"], "nominal_speed": r["config"].nominal_speed,
                     "balance_mm": r["margins"]["balance"], "walk_margin_deg": r["walk_margin_deg"]}
                    for r in result["walkers"]],
        "verified": result["verified"], "best": result["best"]})
    for v in result["verified"]:
        print(f"  #{v['index']}: {v['nominal_speed']:.3f} m/s, nominal "
              f"{'feasible' if v['feasible'] else 'INFEASIBLE'}, balance "
              f"{v['margins']['balance']:.1f} mm, walks {v['survived']}/{v['rollouts']} x "
              f"{settings.verify_seconds:g} s, {v['mean_distance_x']:.2f} m"
              + (f", in MuJoCo {v['survived_mujoco']}/{v['rollouts']}"
                 if "survived_mujoco" in v else ""))
    if result["best"] is None:
        print("no verified gait passed every check and walked from every seed")
        return 1
    best = result["best"]
    lines = [f"# {command}", f"# screen draw #{best['index']}: nominal {best['nominal_speed']:.4f} m/s"]
    import yaml

    body = yaml.safe_dump(best["gait"], sort_keys=False)  # null, not Python's None
    atomic_write_bytes(out / "best.yaml", ("\n".join(lines) + "\n" + body).encode())
    print(f"best: #{best['index']}, {best['nominal_speed']:.3f} m/s -> {out / 'best.yaml'}")
    return 0


def main(argv: list[str] | None = None) -> int:
    s = ScreenSettings()
    p = argparse.ArgumentParser(prog=PROG, description=describe(__doc__).split(": ", 1)[1])
    p.add_argument("--out", type=Path, required=True, metavar="DIR")
    p.add_argument("--draws", type=int, help=f"random gaits (default {s.draws})")
    p.add_argument("--seed", type=int, help=f"seed of the draws (default {s.seed})")
    p.add_argument("--samples", type=int, help=f"samples per cycle in stage 1 (default {s.samples})")
    p.add_argument("--walk-seconds", type=float, help=f"stage 2 rollouts (default {s.walk_seconds:g})")
    p.add_argument("--walk-seeds", type=int, help=f"stage 2 seeds (default {s.walk_seeds})")
    p.add_argument("--verify", type=int, help=f"walkers verified in stage 3 (default {s.verify})")
    p.add_argument("--verify-seconds", type=float,
                   help=f"stage 3 rollouts (default {s.verify_seconds:g})")
    p.add_argument("--verify-seeds", type=int, help=f"stage 3 seeds (default {s.verify_seeds})")
    p.add_argument("--min-balance", type=float,
                   help=f"stage 3 needs this balance margin, mm (default {s.min_balance:g})")
    p.add_argument("--trunk-plan", help=f"gait.trunk_plan of every draw: {', '.join(TRUNK_PLANS)} "
                   f"(default: the base's)")
    p.add_argument("--swing-ramp", type=float,
                   help="gait.swing_ramp of every draw, in (0, 0.5] (default: the base's)")
    p.add_argument("--base", type=Path, metavar="FILE.yaml",
                   help="gait whose fields outside the box every draw keeps (default: the "
                        "GaitConfig defaults)")
    p.add_argument("--capture-step", type=Path, metavar="FILE.yaml",
                   help="stages 2 and 3 on the capture-step reference (a variant): "
                        "control.capture_step fields, enabled whatever the file says")
    p.add_argument("--mujoco-walk", action="store_true",
                   help="stages 2 and 3 in MuJoCo too (feasibility's walks_alone_mujoco): a "
                        "walker must walk in both simulators")
    p.add_argument("--box", nargs=3, action="append", metavar=("NAME", "LOW", "HIGH"),
                   help="replace one interval of the box (repeatable; defaults: ScreenBox)")
    return run_main(_main, p, argv)


if __name__ == "__main__":
    sys.exit(main())
