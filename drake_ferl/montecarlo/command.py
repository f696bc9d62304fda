"""``python -m drake_ferl.montecarlo``: Monte Carlo push-recovery analysis of walking policies.

Usage::

    python -m drake_ferl.montecarlo [RUN_DIR ...] [--reference-only] --out DIR
        [--trials N] [--seed S] [--force-range MIN MAX] [--duration MIN [MAX]]
        [--pushes-per-cycle MIN [MAX]] [--directions D [D ...]] [--horizon SECONDS]
        [--recover-tilt DEG] [--torque-speed-servo] [--workers N] [--backend {local,ray}]
        [--address ADDR]
        [--resume | --force] [--replay INDEX [--html FILE]]

The trial design, the seeding and the output files are described in ``drake_ferl.montecarlo``.
This module holds the command line: options, the output folder, resume and replay.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import signal
import sys
from pathlib import Path

from drake_ferl.cli import (
    UsageError,
    check_output_dir,
    describe,
    raise_keyboard_interrupt,
    run_main,
    write_json,
)
from drake_ferl.config import GaitConfig
from drake_ferl.config_io import ConfigError, atomic_write_text, from_dict, with_overrides
from drake_ferl.mirror import MIRROR_MODES
from drake_ferl.montecarlo.backends import run_local, run_ray
from drake_ferl.montecarlo.records import (
    RECORDS_FILE,
    SETTINGS_FILE,
    SUMMARY_FILE,
    RecordWriter,
    read_records,
)
from drake_ferl.montecarlo.report import (
    IMPULSE_PLOT,
    PHASE_DIRECTION_PLOT,
    fractions_of_bound,
    ideal_survival,
    summarize,
    write_plots,
)
from drake_ferl.montecarlo.sampling import push_cycle
from drake_ferl.montecarlo.settings import (
    AXIS_DIRECTIONS,
    BACKENDS,
    CAPTURE_STEP_LABEL,
    REFERENCE_LABEL,
    TRIAL_FIELDS,
    MonteCarloConfig,
    PolicySpec,
)
from drake_ferl.montecarlo.trials import build_simulation, policy_scenario, simulate_trial
from drake_ferl.ray_backend import check_ray

# --- CLI ------------------------------------------------------------------------------------

def _parser() -> argparse.ArgumentParser:
    d = MonteCarloConfig()
    p = argparse.ArgumentParser(prog="python -m drake_ferl.montecarlo",
                                description=describe(__doc__).split(": ", 1)[-1])
    p.add_argument("run_dirs", type=Path, nargs="*", metavar="RUN_DIR", help="policy run folders")
    p.add_argument("--reference-only", action="store_true",
                   help="also test the reference gait alone (w = 0), labelled 'reference'")
    p.add_argument("--capture-step", action="store_true",
                   help="also test the reference alone with capture-point footholds (a "
                        "variant beyond the paper), labelled 'reference_capture_step'")
    p.add_argument("--gait", type=Path, metavar="FILE.yaml",
                   help="the reference's gait with --reference-only (default: the defaults; a "
                        "run folder's policy walks on its own config's gait)")
    p.add_argument("--out", type=Path, help="output folder (required, except for --replay)")
    p.add_argument("--trials", type=int, help=f"trials per policy (default {d.trials})")
    p.add_argument("--seed", type=int, help=f"trial i draws from SeedSequence([seed, i]) (default {d.seed})")
    p.add_argument("--force-range", type=float, nargs=2, metavar=("MIN", "MAX"),
                   help=f"push magnitude [N] (default {d.force_min:g} {d.force_max:g})")
    p.add_argument("--duration", type=float, nargs="+", metavar="S",
                   help=f"push duration [s], one value or MIN MAX (default {d.duration_min:g})")
    p.add_argument("--pushes-per-cycle", type=int, nargs="+", metavar="K",
                   help=f"pushes in the pushed cycle, K or MIN MAX (default {d.pushes_min})")
    p.add_argument("--directions", nargs="+", choices=AXIS_DIRECTIONS, metavar="D",
                   help=f"world directions to draw from (default all: {' '.join(d.directions)})")
    p.add_argument("--horizon", type=float, help=f"seconds per trial (default {d.horizon:g})")
    p.add_argument("--cycles-after-ramp", type=int, metavar="N",
                   help="push N whole gait cycles later than the first one after the start-up "
                        f"ramp, into steadier walking (default {d.cycles_after_ramp})")
    p.add_argument("--recover-tilt", type=float, metavar="DEG",
                   help=f"recovered: trunk tilt back under this (default {d.recover_tilt:g} deg)")
    p.add_argument("--workers", type=int, help=f"worker processes (default {d.workers})")
    p.add_argument("--backend", choices=BACKENDS, help=f"default {d.backend}")
    p.add_argument("--address", help="with --backend ray: the cluster (default: start Ray locally)")
    p.add_argument("--torque-speed-servo", action="store_true",
                   help="every policy on the servos' torque-speed line (sim.servo_torque_speed, "
                        "a variant), whatever it trained on")
    p.add_argument("--mirror", choices=MIRROR_MODES, default="none",
                   help="each run folder's policy as trained (none), in the mirror world "
                        "(mirrored: left and right swapped) or the mean of both (symmetrized); "
                        "labelled RUN+MODE (default none)")
    p.add_argument("--impulse-bins", type=int, help=f"default {d.impulse_bins}")
    p.add_argument("--phase-bins", type=int, help=f"default {d.phase_bins}")
    mode = p.add_mutually_exclusive_group()
    mode.add_argument("--resume", action="store_true",
                      help="keep --out's records and run only the missing trials")
    mode.add_argument("--force", action="store_true", help="discard --out's existing records")
    p.add_argument("--replay", type=int, metavar="INDEX",
                   help="re-run trial INDEX of one policy alone and print its record")
    p.add_argument("--html", type=Path, help="with --replay: write a Meshcat replay (StaticHtml)")
    return p


def _range(values: list | None, flag: str) -> tuple | None:
    if values is None:
        return None
    if len(values) > 2:
        raise UsageError(f"{flag} takes one value or MIN MAX, got {' '.join(map(str, values))}")
    return values[0], values[-1]


def _settings(args: argparse.Namespace, base: MonteCarloConfig) -> MonteCarloConfig:
    force = args.force_range
    duration = _range(args.duration, "--duration")
    pushes = _range(args.pushes_per_cycle, "--pushes-per-cycle")
    return with_overrides(
        base, trials=args.trials, seed=args.seed,
        force_min=force[0] if force else None, force_max=force[1] if force else None,
        duration_min=duration[0] if duration else None, duration_max=duration[1] if duration else None,
        pushes_min=pushes[0] if pushes else None, pushes_max=pushes[1] if pushes else None,
        directions=tuple(args.directions) if args.directions else None,
        horizon=args.horizon, cycles_after_ramp=args.cycles_after_ramp,
        recover_tilt=args.recover_tilt, workers=args.workers,
        backend=args.backend, impulse_bins=args.impulse_bins, phase_bins=args.phase_bins,
        torque_speed_servo=True if args.torque_speed_servo else None)


def _stored_settings(out: Path | None) -> MonteCarloConfig | None:
    path = out / SETTINGS_FILE if out else None
    if path is None or not path.is_file():
        return None
    try:
        return from_dict(MonteCarloConfig, json.loads(path.read_text()))
    except (json.JSONDecodeError, ConfigError) as error:
        raise UsageError(f"{path} is unreadable: {error}") from None


def _policies(args: argparse.Namespace) -> list[PolicySpec]:
    gait = str(args.gait) if args.gait else None
    if gait and not (args.reference_only or args.capture_step):
        raise UsageError("--gait sets the reference's gait: it goes with --reference-only "
                         "or --capture-step")
    specs = [PolicySpec(REFERENCE_LABEL, gait=gait)] if args.reference_only else []
    if args.capture_step:
        specs.append(PolicySpec(CAPTURE_STEP_LABEL, gait=gait, capture_step=True))
    names = [Path(p).name for p in args.run_dirs]
    for path, name in zip(args.run_dirs, names, strict=True):
        label = (name if names.count(name) == 1 and name not in (REFERENCE_LABEL, CAPTURE_STEP_LABEL)
                 else str(path))
        if args.mirror != "none":
            label = f"{label}+{args.mirror}"
        specs.append(PolicySpec(label, str(path), mirror=args.mirror))
    if not specs:
        raise UsageError("give one or more RUN_DIRs, --reference-only or --capture-step")
    if len({s.label for s in specs}) != len(specs):
        raise UsageError(f"a run folder is given twice: {' '.join(map(str, args.run_dirs))}")
    return specs


def _validate_policy(policy: PolicySpec, settings: MonteCarloConfig) -> None:
    if policy.run_dir is not None:
        from drake_ferl.policy_io import load_policy

        load_policy(policy.run_dir)  # a missing model or normalisation is a UsageError
    gait = policy_scenario(policy).gait
    end = (push_cycle(gait, settings.cycles_after_ramp) + 1) * gait.period
    if settings.horizon < end:
        raise UsageError(f"--horizon {settings.horizon:g} s ends before the pushed gait cycle of "
                         f"{policy.label} does ({end:g} s)")


def _replay(args: argparse.Namespace, policies: list[PolicySpec], settings: MonteCarloConfig) -> int:
    if len(policies) != 1:
        raise UsageError("--replay re-runs one policy: give one RUN_DIR or --reference-only")
    if args.replay < 0:
        raise UsageError(f"--replay INDEX must be >= 0, got {args.replay}")
    (policy,) = policies
    meshcat = None
    if args.html:
        from drake_ferl.viewer import start_meshcat

        meshcat = start_meshcat()
    simulation = build_simulation(policy, meshcat=meshcat)
    start = simulation.ferl.visualizer.StartRecording if meshcat is not None else None
    record = simulate_trial(simulation, policy, settings, args.replay, on_reset=start)
    print(json.dumps(record))
    if meshcat is not None:
        simulation.ferl.visualizer.StopRecording()
        simulation.ferl.visualizer.PublishRecording()
        atomic_write_text(args.html, meshcat.StaticHtml())
        print(f"wrote {args.html}", file=sys.stderr)
    if args.out is not None:
        stored = [r for r in read_records(args.out / RECORDS_FILE)
                  if r.get("policy") == policy.label and r.get("index") == args.replay]
        if stored:
            same = stored[-1] == json.loads(json.dumps(record))
            print(f"{'matches' if same else 'DIFFERS FROM'} the record in {args.out / RECORDS_FILE}",
                  file=sys.stderr)
    return 0


def _prepare_out(args: argparse.Namespace, settings: MonteCarloConfig,
                 stored: MonteCarloConfig | None) -> set[tuple[str, int]]:
    """Make --out ready; returns the (policy, index) pairs already done."""
    out = args.out
    records_path = out / RECORDS_FILE
    if out.exists() and not out.is_dir():
        raise UsageError(f"--out {out} is not a folder")
    check_output_dir(out)
    nonempty = records_path.is_file() and records_path.stat().st_size > 0
    done: set[tuple[str, int]] = set()
    if args.resume:
        if stored is not None:
            for name in TRIAL_FIELDS:
                mine, theirs = getattr(settings, name), getattr(stored, name)
                if mine != theirs:
                    raise UsageError(f"--resume: {name} is {mine} here but {theirs} in "
                                     f"{out / SETTINGS_FILE}; use the same settings or a new --out")
        elif nonempty:
            raise UsageError(f"--resume: {out} has records but no {SETTINGS_FILE}")
        done = {(r["policy"], r["index"]) for r in read_records(records_path, repair=True)}
    elif nonempty and not args.force:
        raise UsageError(f"{records_path} already has records; pass --resume to complete them "
                         f"or --force to discard them")
    out.mkdir(parents=True, exist_ok=True)
    if args.force or not args.resume:
        for name in (RECORDS_FILE, SUMMARY_FILE, IMPULSE_PLOT, PHASE_DIRECTION_PLOT):
            (out / name).unlink(missing_ok=True)
    write_json(out / SETTINGS_FILE, dataclasses.asdict(settings))
    return done


def _finish(out: Path, settings: MonteCarloConfig, gait: GaitConfig) -> None:
    from drake_ferl.push_bounds import push_bounds

    records = read_records(out / RECORDS_FILE)
    summary = summarize(records, settings)
    summary["push_bounds"] = {"gait": dataclasses.asdict(gait), **push_bounds(gait)}
    summary["fraction_of_bound"] = fractions_of_bound(summary)
    summary["ideal_survival"] = ideal_survival(records, summary["push_bounds"])
    write_json(out / SUMMARY_FILE, summary)
    write_plots(summary, out)
    print(f"{'policy':<24} {'trials':>6} {'survived':>8} {'95 % interval':>15} {'recover s':>9}")
    for label, s in summary["policies"].items():
        stats = s["survival"]
        interval = (f"[{stats['ci95'][0]:.0%}, {stats['ci95'][1]:.0%}]" if stats["ci95"] else "-")
        survived = f"{stats['p']:.0%}" if stats["p"] is not None else "-"
        recover = f"{s['mean_recover_time']:.2f}" if s["mean_recover_time"] is not None else "-"
        print(f"{label:<24} {s['trials']:>6} {survived:>8} {interval:>15} {recover:>9}")
    for label, f in summary["fraction_of_bound"].items():
        fit = summary["policies"][label]["impulse_fit"]
        print(f"{label:<24} 50 % survival at {fit['x50']:.3f} N s = {f['x50_over_ankle']:.2f} of the "
              f"ankle bound, {f['x50_over_one_step']:.2f} of the one-step bound ({f['bound']}); "
              f"90 % at {fit['x90']:.3f} N s")
    ideal = summary["ideal_survival"]
    if ideal:
        print(f"{'an ideal controller':<24} of the same {ideal['trials']} trials survives "
              f"{ideal['ankle']:.0%} with the ankle alone, {ideal['one_step']:.0%} with one step, "
              f"{ideal['two_steps']:.0%} with two, {ideal['any_steps']:.0%} with any number")
    print(f"wrote {out / SUMMARY_FILE}, {out / IMPULSE_PLOT}, {out / PHASE_DIRECTION_PLOT}")


def _montecarlo(args: argparse.Namespace) -> int:
    policies = _policies(args)
    stored = _stored_settings(args.out) if (args.resume or args.replay is not None) else None
    settings = _settings(args, stored or MonteCarloConfig())
    policies = [dataclasses.replace(p, torque_speed_servo=settings.torque_speed_servo)
                for p in policies]
    for policy in policies:
        _validate_policy(policy, settings)
    if args.html is not None and args.replay is None:
        raise UsageError("--html needs --replay INDEX")
    if args.replay is not None:
        return _replay(args, policies, settings)
    if args.out is None:
        raise UsageError("--out DIR is required")
    if settings.backend == "ray":
        check_ray(args.address)
    elif args.address is not None:
        raise UsageError("--address needs --backend ray")
    done = _prepare_out(args, settings, stored)
    tasks = [(p, i) for i in range(settings.trials) for p in policies if (p.label, i) not in done]
    from tqdm import tqdm

    writer = RecordWriter(args.out / RECORDS_FILE)
    bar = tqdm(total=len(tasks), unit="trial", desc="monte carlo", mininterval=1.0)
    if len(tasks) < settings.trials * len(policies):
        bar.write(f"resuming: {settings.trials * len(policies) - len(tasks)} trials already done")

    def on_record(record: dict) -> None:
        writer.write(record)
        bar.update(1)

    # Ctrl-C and SIGTERM stop the run cleanly, even in a process started in the background by
    # a shell script, which inherits SIGINT ignored.
    previous = {s: signal.signal(s, raise_keyboard_interrupt)
                for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        if settings.backend == "ray":
            run_ray(tasks, settings, on_record, args.address)
        else:
            run_local(tasks, settings, on_record)
    except KeyboardInterrupt:
        bar.close()
        writer.close()
        print(f"interrupted: the finished trials are in {args.out / RECORDS_FILE}; "
              "rerun with --resume to complete them", file=sys.stderr)
        _finish(args.out, settings, policy_scenario(policies[0]).gait)
        return 130
    finally:
        for number, handler in previous.items():
            signal.signal(number, handler)
        bar.close()
        writer.close()
    _finish(args.out, settings, policy_scenario(policies[0]).gait)
    return 0


def main(argv: list[str] | None = None) -> int:
    return run_main(_montecarlo, _parser(), argv)
