"""``python -m drake_ferl.sweep``: train and evaluate a grid of FERL / plain-RL runs.

What the grid is, how runs are resumed and the backends are described in ``drake_ferl.sweep``.
"""

from __future__ import annotations

import argparse
import signal
import sys
from pathlib import Path

from drake_ferl.cli import UsageError, describe, raise_keyboard_interrupt, run_main, write_json
from drake_ferl.config import GaitConfig
from drake_ferl.config_io import load_config, with_overrides
from drake_ferl.sweep.backends import ProgressPoller, describe_result, run_local, run_ray
from drake_ferl.sweep.grid import BACKENDS, SweepConfig, expected_train_config, load_grid
from drake_ferl.sweep.plan import STATUS_FILE, job_progress, job_state, plan


def _parser() -> argparse.ArgumentParser:
    d = SweepConfig()
    p = argparse.ArgumentParser(prog="python -m drake_ferl.sweep",
                                description=describe(__doc__))
    p.add_argument("--grid", type=Path, metavar="FILE.yaml",
                   help="a SweepConfig YAML (default: the weight sweep)")
    p.add_argument("--out", type=Path, default=Path("runs/sweep"),
                   help="where the run folders go (default runs/sweep)")
    p.add_argument("--only", nargs="+", metavar="NAME",
                   help="run only these entries (all their seeds) or runs (ENTRY-seedN)")
    p.add_argument("--timesteps", type=int, help=f"env steps per run (default {d.timesteps:,})")
    p.add_argument("--parallel", type=int, help=f"local runs at once (default {d.parallel})")
    p.add_argument("--backend", choices=BACKENDS, default="local")
    p.add_argument("--address", help="with --backend ray: the cluster (default: start Ray locally)")
    p.add_argument("--status", action="store_true", help="list the runs and what each needs; run nothing")
    return p


def _sweep(args: argparse.Namespace) -> int:
    config = load_grid(args.grid)
    config = with_overrides(config, timesteps=args.timesteps, parallel=args.parallel)
    for name, path in (("base_config", config.base_config), ("gait", config.gait)):
        if path is not None and not Path(path).is_file():
            raise UsageError(f"the grid's {name} {path} does not exist")
    for entry in config.entries:
        if entry.config is not None and not Path(entry.config).is_file():
            raise UsageError(f"entry {entry.name!r}: config {entry.config} does not exist")
        expected_train_config(config, entry)  # a bad file is named now, not in a run's log
    if config.gait:
        load_config(GaitConfig, config.gait)
    if args.backend == "ray":
        from drake_ferl.ray_backend import check_ray

        check_ray(args.address)
    elif args.address is not None:
        raise UsageError("--address needs --backend ray")
    jobs = plan(config, args.out, args.only)
    width = max((len(job.name) for job in jobs), default=0) + 2
    for job in jobs:
        print(f"{job.name:<{width}}{job_state(job):<10}{job_progress(job)}".rstrip())
    if args.status:
        return 0
    todo = [j for j in jobs if job_state(j) != "complete"]
    results = {}
    status_path = args.out / STATUS_FILE

    def on_result(result: dict) -> None:
        results[result["name"]] = result
        poller.write(describe_result(result))
        write_json(status_path, {"runs": [results.get(j.name, {"name": j.name,
                                                                "status": job_state(j)})
                                          for j in jobs]})

    previous = signal.signal(signal.SIGTERM, raise_keyboard_interrupt)
    interrupted = False
    try:
        with ProgressPoller(todo) as poller:
            if args.backend == "ray":
                run_ray(todo, config, on_result, args.address)
            else:
                run_local(todo, config.parallel, on_result)
    except KeyboardInterrupt:
        interrupted = True
    finally:
        signal.signal(signal.SIGTERM, previous)
    failed = [r for r in results.values() if r["status"] == "failed"]
    if interrupted or any(r["status"] == "interrupted" for r in results.values()):
        print("interrupted: the trainings saved checkpoints; run the same command to resume",
              file=sys.stderr)
        return 130
    if failed:
        print(f"{len(failed)} run(s) failed: {', '.join(r['name'] for r in failed)}",
              file=sys.stderr)
        return 1
    print(f"sweep complete: {len(jobs)} runs in {args.out}")
    return 0



def main(argv: list[str] | None = None) -> int:
    return run_main(_sweep, _parser(), argv)
