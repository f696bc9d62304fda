"""``python -m drake_ferl.montecarlo``: Monte Carlo push-recovery analysis of walking policies.

Usage::

    python -m drake_ferl.montecarlo [RUN_DIR ...] [--reference-only] --out DIR
        [--trials N] [--seed S] [--force-range MIN MAX] [--duration MIN [MAX]]
        [--pushes-per-cycle MIN [MAX]] [--directions D [D ...]] [--horizon SECONDS]
        [--recover-tilt DEG] [--workers N] [--backend {local,ray}] [--address ADDR]
        [--resume | --force] [--replay INDEX [--html FILE]]

Trial design. Every trial walks one policy (a run folder, or the reference gait alone with
w = 0) in the closed-loop Drake diagram for ``--horizon`` seconds from rest, and pushes it in
ONE gait cycle: the first whole cycle after the start-up ramp (cycle
``ceil(ramp_time / period)``, at least 1: the second cycle for the default gait). The trial's
*primary* push starts at a gait phase drawn uniformly in [0, 1) of that cycle, with a
magnitude uniform in ``--force-range`` (default the paper's 10-300 N), a duration uniform in
``--duration`` (default 5 ms) and a direction drawn uniformly from ``--directions``: the six
world axis directions x+, x-, y+, y-, z+, z- (Drake's world: x forward, y left, z up), as in
the paper's schedule, so survival can be binned by axis. With ``--pushes-per-cycle MIN MAX``
the trial draws k in [MIN, MAX] and adds k - 1 further pushes in the same cycle, each drawn
like the primary one. The record's headline fields (force, magnitude, duration, impulse,
direction, phase, time) describe the primary push, and the summary bins survival against it;
every push is listed under ``pushes``. Impulse = magnitude * duration; ``impulse_applied``
is what the discrete plant delivers (it samples the force at its 5 ms steps).

A trial survives when it does not fall within the horizon (the fall test of
``rollout.is_fallen``). ``recover_time`` is the time from the start of the primary push until
the trunk tilt (angle of its z axis from world z) is back under ``--recover-tilt`` and stays
under it to the horizon: 0 if it never went above, None after a fall or when it is still above
at the horizon. The default threshold is 15 degrees, not 10: the unperturbed reference gait
sways to about 11 degrees.

Seeding. Trial i draws everything from its own generator,
``np.random.default_rng(np.random.SeedSequence([seed, i]))``: first k, then for each push its
phase, magnitude, duration and direction, then the initial joint noise (the scenario's
``initial_joint_noise``). Trial i is the same for every policy (common random numbers, so
policies compare pair by pair) and does not depend on the worker that runs it, so the results
are the same for any ``--workers`` and either backend, and ``--replay i`` re-runs it alone.

Output in ``--out``: ``records.jsonl`` (one JSON object per trial, appended and flushed as each
trial finishes), ``settings.json`` (the trial settings, checked on ``--resume``),
``summary.json`` (survival with Wilson 95 % intervals per policy: overall and against impulse,
direction and phase) and two PNG plots.
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import json
import math
import multiprocessing
import os
import signal
import sys
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

import numpy as np

from drake_ferl.cli import (
    UsageError,
    check_output_dir,
    describe,
    raise_keyboard_interrupt,
    run_main,
    write_json,
)
from drake_ferl.config import (
    ConfigError,
    GaitConfig,
    PerturbationConfig,
    Scenario,
    atomic_write_text,
    from_dict,
    with_overrides,
)
from drake_ferl.figures import save_png
from drake_ferl.ray_backend import THREAD_VARIABLES, check_ray, run_ray_tasks
from drake_ferl.systems.pusher import Push

AXIS_DIRECTIONS = ("x+", "x-", "y+", "y-", "z+", "z-")
BACKENDS = ("local", "ray")
REFERENCE_LABEL = "reference"
RECORDS_FILE = "records.jsonl"
SETTINGS_FILE = "settings.json"
SUMMARY_FILE = "summary.json"
IMPULSE_PLOT = "survival_vs_impulse.png"
PHASE_DIRECTION_PLOT = "survival_vs_phase_direction.png"
WILSON_Z = 1.959963984540054  # two-sided 95 % normal quantile
MAX_PUSHES = 64  # the Pusher's schedule size


@dataclasses.dataclass
class MonteCarloConfig:
    """Every default of the Monte Carlo analysis (the CLI overrides them one by one)."""

    trials: int = 100  # trials per policy
    seed: int = 0  # trial i of every policy draws from SeedSequence([seed, i])
    force_min: float = PerturbationConfig.force_min  # N, push magnitude range
    force_max: float = PerturbationConfig.force_max  # N
    duration_min: float = PerturbationConfig.duration  # s, push duration range
    duration_max: float = PerturbationConfig.duration  # s
    pushes_min: int = PerturbationConfig.pushes_per_cycle  # pushes in the pushed gait cycle
    pushes_max: int = PerturbationConfig.pushes_per_cycle
    directions: tuple[str, ...] = AXIS_DIRECTIONS  # world axis directions to draw from
    horizon: float = 5.0  # s simulated per trial
    recover_tilt: float = 15.0  # deg, "recovered" threshold on the trunk tilt
    workers: int = 2  # local worker processes (the Ray backend starts this many CPUs locally)
    backend: str = "local"  # local (process pool) or ray
    impulse_bins: int = 8  # summary bins over the impulse range
    phase_bins: int = 8  # summary bins over the gait phase [0, 1)

    def __post_init__(self) -> None:
        def require(condition: bool, message: str) -> None:
            if not condition:
                raise ConfigError(message)

        require(self.trials >= 1, f"--trials must be >= 1, got {self.trials}")
        require(self.seed >= 0, f"--seed must be >= 0, got {self.seed}")
        forces = f"--force-range {self.force_min:g} {self.force_max:g}"
        require(math.isfinite(self.force_min) and math.isfinite(self.force_max),
                f"{forces}: both ends must be finite")
        require(self.force_min <= self.force_max, f"{forces} is inverted: MIN must be <= MAX")
        require(self.force_min >= 0, f"{forces}: MIN must be >= 0 N")
        require(self.force_max > 0, f"{forces} is empty: MAX must be > 0 N")
        durations = f"--duration {self.duration_min:g} {self.duration_max:g}"
        require(math.isfinite(self.duration_max), f"{durations}: MAX must be finite")
        require(self.duration_min <= self.duration_max, f"{durations} is inverted: MIN must be <= MAX")
        require(self.duration_min > 0, f"{durations}: MIN must be > 0 s")
        pushes = f"--pushes-per-cycle {self.pushes_min} {self.pushes_max}"
        require(self.pushes_min <= self.pushes_max, f"{pushes} is inverted: MIN must be <= MAX")
        require(self.pushes_min >= 1, f"{pushes}: MIN must be >= 1")
        require(self.pushes_max <= MAX_PUSHES, f"{pushes}: MAX must be <= {MAX_PUSHES}")
        require(len(self.directions) >= 1, "--directions needs at least one direction")
        unknown = [d for d in self.directions if d not in AXIS_DIRECTIONS]
        require(not unknown, f"--directions: unknown direction {unknown[0] if unknown else ''!r} "
                             f"(known: {', '.join(AXIS_DIRECTIONS)})")
        require(len(set(self.directions)) == len(self.directions),
                f"--directions {' '.join(self.directions)} repeats a direction")
        require(math.isfinite(self.horizon) and self.horizon > 0,
                f"--horizon must be > 0 s, got {self.horizon:g}")
        require(0 < self.recover_tilt < 180, f"--recover-tilt must be in (0, 180) deg, "
                                             f"got {self.recover_tilt:g}")
        require(self.workers >= 1, f"--workers must be >= 1, got {self.workers}")
        require(self.backend in BACKENDS, f"--backend must be local or ray, got {self.backend!r}")
        require(self.impulse_bins >= 1, f"--impulse-bins must be >= 1, got {self.impulse_bins}")
        require(self.phase_bins >= 1, f"--phase-bins must be >= 1, got {self.phase_bins}")

    @property
    def impulse_range(self) -> tuple[float, float]:
        """Nominal impulse range of the primary push (N s)."""
        return self.force_min * self.duration_min, self.force_max * self.duration_max


# Fields that define what trial i is: a resumed run must keep them.
TRIAL_FIELDS = ("seed", "force_min", "force_max", "duration_min", "duration_max", "pushes_min",
                "pushes_max", "directions", "horizon", "recover_tilt")


@dataclasses.dataclass(frozen=True)
class PolicySpec:
    """A policy to test, as plain data (Drake objects do not pickle; workers build their own)."""

    label: str  # name in the records: the run folder's name, or "reference"
    run_dir: str | None = None  # None: the reference gait alone (w = 0)
    gait: str | None = None  # the reference's gait YAML (None: the GaitConfig defaults)


# --- sampling -------------------------------------------------------------------------------

def trial_rng(seed: int, index: int) -> np.random.Generator:
    """Trial ``index``'s own generator: independent of every other trial and of scheduling."""
    return np.random.default_rng(np.random.SeedSequence([seed, index]))


def push_cycle(gait: GaitConfig) -> int:
    """Index of the pushed gait cycle: the first whole cycle after the start-up ramp."""
    return max(1, math.ceil(gait.ramp_time / gait.period - 1e-9))


def direction_vector(direction: str) -> np.ndarray:
    """Unit world vector of an axis direction such as ``"y-"``."""
    vector = np.zeros(3)
    vector["xyz".index(direction[0])] = 1.0 if direction[1] == "+" else -1.0
    return vector


@dataclasses.dataclass(frozen=True)
class SampledPush:
    push: Push
    magnitude: float  # N
    direction: str  # one of AXIS_DIRECTIONS
    phase: float  # in [0, 1) of the pushed cycle


def sample_trial(rng: np.random.Generator, settings: MonteCarloConfig,
                 gait: GaitConfig) -> list[SampledPush]:
    """A trial's pushes, the primary push first. Draws, in order: k, then per push its phase,
    magnitude, duration and direction."""
    count = int(rng.integers(settings.pushes_min, settings.pushes_max + 1))
    cycle = push_cycle(gait)
    pushes = []
    for _ in range(count):
        phase = float(rng.uniform())
        magnitude = float(rng.uniform(settings.force_min, settings.force_max))
        duration = float(rng.uniform(settings.duration_min, settings.duration_max))
        direction = settings.directions[int(rng.integers(len(settings.directions)))]
        force = tuple(float(f) for f in magnitude * direction_vector(direction))
        pushes.append(SampledPush(Push((cycle + phase) * gait.period, duration, force),
                                  magnitude, direction, phase))
    return pushes


def applied_impulse(push: Push, time_step: float) -> float:
    """The impulse the discrete plant delivers: the force is held over each plant step whose
    start time falls inside [time, time + duration)."""
    first = math.ceil(push.time / time_step - 1e-9)
    end = math.ceil((push.time + push.duration) / time_step - 1e-9)
    return float(np.linalg.norm(push.force) * time_step * max(0, end - first))


# --- statistics -----------------------------------------------------------------------------

def wilson_interval(successes: int, n: int, z: float = WILSON_Z) -> tuple[float, float] | None:
    """Wilson score interval of a binomial proportion (None for n = 0)."""
    if n == 0:
        return None
    p = successes / n
    denominator = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denominator
    half = z / denominator * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    # Exact ends at 0 and n successes (rounding would leave the bound a hair inside p).
    low = 0.0 if successes == 0 else max(0.0, centre - half)
    high = 1.0 if successes == n else min(1.0, centre + half)
    return low, high


def recover_time(times: np.ndarray, tilt: np.ndarray, push_time: float, threshold: float,
                 fell: bool) -> float | None:
    """Seconds from ``push_time`` until ``tilt`` is under ``threshold`` for good (see the
    module docstring); None after a fall or if it is above at the last sample."""
    if fell:
        return None
    after = times >= push_time - 1e-9
    t, a = times[after], tilt[after]
    above = np.flatnonzero(a >= threshold)
    if above.size == 0:
        return 0.0
    last = int(above[-1])
    if last == len(a) - 1:
        return None
    return float(t[last + 1] - push_time)


def _stats(records: list[dict]) -> dict:
    n = len(records)
    survived = sum(1 for r in records if r["survived"])
    interval = wilson_interval(survived, n)
    return {"n": n, "survived": survived, "p": survived / n if n else None,
            "ci95": list(interval) if interval else None}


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
            "by_direction": {d: _stats([r for r in ok if r["direction"] == d])
                             for d in settings.directions},
            "by_phase": _binned(ok, "phase", 0.0, 1.0, settings.phase_bins),
        }
    return {"settings": dataclasses.asdict(settings), "wilson_z": WILSON_Z,
            "binned_on": "the primary push (impulse = magnitude * duration)",
            "policies": policies}


# --- one trial ------------------------------------------------------------------------------

@dataclasses.dataclass
class TrialSimulation:
    ferl: object
    rollout: object
    scenario: Scenario


_SIMULATIONS: dict[PolicySpec, TrialSimulation] = {}  # per process: built once, reused per trial


def policy_scenario(policy: PolicySpec) -> Scenario:
    """The scenario a policy walks in (validates a run folder without loading its model)."""
    from drake_ferl.evaluate import reference_scenario, run_env_config, scenario_for_task

    if policy.run_dir is None:
        return reference_scenario(policy.gait)
    from drake_ferl.policy_io import CONFIG_FILE, read_run_config

    try:
        scenario = from_dict(Scenario, read_run_config(Path(policy.run_dir))["scenario"], "scenario")
    except ConfigError as error:
        raise UsageError(f"{Path(policy.run_dir) / CONFIG_FILE}: {error}") from None
    return scenario_for_task(scenario, run_env_config(Path(policy.run_dir), perturb=None).task)


def build_simulation(policy: PolicySpec, meshcat=None) -> TrialSimulation:
    """The closed-loop diagram (with a Pusher) of ``policy`` and a Rollout over it."""
    from drake_ferl.diagram import build_closed_loop
    from drake_ferl.rollout import Rollout

    scenario = policy_scenario(policy)
    act, include_phase = None, False
    if policy.run_dir is not None:
        import torch

        from drake_ferl.policy_io import load_policy

        torch.set_num_threads(1)  # the same arithmetic in every process
        loaded = load_policy(policy.run_dir)
        act, include_phase = loaded.act, loaded.include_phase
    ferl = build_closed_loop(scenario, act, include_phase=include_phase, include_pusher=True,
                             meshcat=meshcat)
    return TrialSimulation(ferl, Rollout(ferl), scenario)


def run_trial(policy: PolicySpec, settings: MonteCarloConfig, index: int) -> dict:
    """Trial ``index`` of ``policy``: its JSON-ready record. Reuses this process's diagram."""
    simulation = _SIMULATIONS.get(policy)
    if simulation is None:
        simulation = _SIMULATIONS[policy] = build_simulation(policy)
    return simulate_trial(simulation, policy, settings, index)


def simulate_trial(simulation: TrialSimulation, policy: PolicySpec, settings: MonteCarloConfig,
                   index: int, *, on_reset: Callable[[], None] | None = None) -> dict:
    """Trial ``index`` on a built simulation; ``on_reset`` runs after the reset (e.g. to start
    a Meshcat recording)."""
    scenario = simulation.scenario
    rng = trial_rng(settings.seed, index)
    sampled = sample_trial(rng, settings, scenario.gait)
    primary = sampled[0]
    time_step = scenario.sim.time_step
    simulation.rollout.reset(rng, [s.push for s in sampled])  # then draws the joint noise
    if on_reset is not None:
        on_reset()
    record = {
        "policy": policy.label, "run_dir": policy.run_dir, "index": index,
        "seed": settings.seed, "seed_sequence": [settings.seed, index],
        "force": list(primary.push.force), "magnitude": primary.magnitude,
        "duration": primary.push.duration, "impulse": primary.push.impulse,
        "impulse_applied": applied_impulse(primary.push, time_step),
        "direction": primary.direction, "direction_vector": direction_vector(primary.direction).tolist(),
        "phase": primary.phase, "time": primary.push.time, "cycle": push_cycle(scenario.gait),
        "pushes_per_cycle": len(sampled),
        "pushes": [{"time": s.push.time, "phase": s.phase, "duration": s.push.duration,
                    "force": list(s.push.force), "magnitude": s.magnitude,
                    "direction": s.direction, "impulse": s.push.impulse} for s in sampled],
        "impulse_total": float(sum(s.push.impulse for s in sampled)),
        "horizon": settings.horizon, "recover_tilt": settings.recover_tilt,
    }
    result = simulation.rollout.run(settings.horizon, stop_on_fall=True, record=True)
    if result.simulator_error is not None:  # e.g. the contact solver failing under a huge push
        record.update(survived=None, fell=None, fall_time=None, recover_time=None,
                      peak_tilt=None, distance_x=None, lateral_drift=None,
                      simulator_error=result.simulator_error)
        return record
    trace = result.trace
    from drake_ferl.rollout import trace_tilt

    tilt = trace_tilt(trace)
    after = trace["time"] >= primary.push.time - 1e-9
    record.update(
        survived=not result.fell, fell=result.fell, fall_time=result.fall_time,
        recover_time=recover_time(trace["time"], tilt, primary.push.time,
                                  math.radians(settings.recover_tilt), result.fell),
        peak_tilt=float(np.degrees(tilt[after].max())) if after.any() else None,
        distance_x=result.distance_x, lateral_drift=result.lateral_drift, simulator_error=None)
    return record


# --- records --------------------------------------------------------------------------------

def read_records(path: Path, *, repair: bool = False) -> list[dict]:
    """The records of ``path``. A partial last line (a write cut short) is dropped, and with
    ``repair`` cut off the file, so appending goes on cleanly."""
    if not path.is_file():
        return []
    data = path.read_bytes()
    complete_end = data.rfind(b"\n") + 1
    records = []
    for number, line in enumerate(data[:complete_end].splitlines(), 1):
        if not line.strip():
            continue
        try:
            records.append(json.loads(line))
        except json.JSONDecodeError:
            raise UsageError(f"{path}:{number} is not a JSON record; repair or remove it") from None
    tail = data[complete_end:]
    if tail.strip():
        try:
            records.append(json.loads(tail))
            complete = True
        except json.JSONDecodeError:
            complete = False
        if repair:
            with open(path, "r+b") as handle:
                if complete:  # a whole record without its newline
                    handle.seek(0, os.SEEK_END)
                    handle.write(b"\n")
                else:
                    handle.truncate(complete_end)
    return records


class RecordWriter:
    """Appends one JSON line per record, flushed and synced, so a crash loses no finished one."""

    def __init__(self, path: Path) -> None:
        self._handle = open(path, "a", encoding="utf-8")  # closed in close()

    def write(self, record: dict) -> None:
        self._handle.write(json.dumps(record) + "\n")
        self._handle.flush()
        os.fsync(self._handle.fileno())

    def close(self) -> None:
        self._handle.close()


# --- backends -------------------------------------------------------------------------------

Task = tuple[PolicySpec, int]


@contextlib.contextmanager
def _single_threaded_children() -> Iterator[None]:
    """OMP_NUM_THREADS=1 (and the BLAS equivalents) in the environment workers start with."""
    saved = {name: os.environ.get(name) for name in THREAD_VARIABLES}
    os.environ.update(dict.fromkeys(THREAD_VARIABLES, "1"))
    try:
        yield
    finally:
        for name, value in saved.items():
            if value is None:
                os.environ.pop(name, None)
            else:
                os.environ[name] = value


def _init_worker() -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's to handle


def run_local(tasks: Sequence[Task], settings: MonteCarloConfig,
              on_record: Callable[[dict], None]) -> None:
    """Run ``tasks`` in a pool of spawned worker processes, reporting records as they finish."""
    if not tasks:
        return
    context = multiprocessing.get_context("spawn")
    with _single_threaded_children():
        pool = ProcessPoolExecutor(max_workers=min(settings.workers, len(tasks)),
                                   mp_context=context, initializer=_init_worker)
        try:
            futures = [pool.submit(run_trial, policy, settings, index) for policy, index in tasks]
            for future in as_completed(futures):
                on_record(future.result())
        except BaseException:
            # Stop the workers too: shutdown alone lets the running trials finish, and a
            # parent killed meanwhile leaves them orphaned.
            workers = list(getattr(pool, "_processes", {}).values())
            pool.shutdown(wait=False, cancel_futures=True)
            for worker in workers:
                worker.terminate()
            for worker in workers:
                worker.join(timeout=10)
            raise
        pool.shutdown(wait=True)


def run_ray(tasks: Sequence[Task], settings: MonteCarloConfig, on_record: Callable[[dict], None],
            address: str | None = None) -> None:
    """Run ``tasks`` as Ray tasks (one CPU each) on ``address``, or on a local instance of
    ``workers`` CPUs."""
    run_ray_tasks(run_trial, [(policy, settings, index) for policy, index in tasks], num_cpus=1,
                  on_result=on_record, address=address, local_cpus=settings.workers)


# --- plots ----------------------------------------------------------------------------------

def _errorbars(ax, x: np.ndarray, rows: list[dict], label: str, **style) -> None:
    keep = [k for k, r in enumerate(rows) if r["n"] > 0]
    if not keep:
        return
    p = np.array([rows[k]["p"] for k in keep])
    lo = np.array([rows[k]["ci95"][0] for k in keep])
    hi = np.array([rows[k]["ci95"][1] for k in keep])
    yerr = [np.maximum(p - lo, 0.0), np.maximum(hi - p, 0.0)]
    ax.errorbar(np.asarray(x)[keep], p, yerr=yerr, capsize=3, label=label, **style)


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
        _errorbars(ax, centres + offset, bins, f"{label} (n={s['survival']['n']})", marker="o")
    ax.set(xlabel="impulse of the push [N s]", ylabel="survival probability", ylim=(-0.05, 1.05),
           title="Survival against push impulse (Wilson 95 % intervals)")
    ax.grid(alpha=0.3)
    if policies:
        ax.legend()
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


# --- CLI ------------------------------------------------------------------------------------

def _parser() -> argparse.ArgumentParser:
    d = MonteCarloConfig()
    p = argparse.ArgumentParser(prog="python -m drake_ferl.montecarlo",
                                description=describe(__doc__).split(": ", 1)[-1])
    p.add_argument("run_dirs", type=Path, nargs="*", metavar="RUN_DIR", help="policy run folders")
    p.add_argument("--reference-only", action="store_true",
                   help="also test the reference gait alone (w = 0), labelled 'reference'")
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
    p.add_argument("--recover-tilt", type=float, metavar="DEG",
                   help=f"recovered: trunk tilt back under this (default {d.recover_tilt:g} deg)")
    p.add_argument("--workers", type=int, help=f"worker processes (default {d.workers})")
    p.add_argument("--backend", choices=BACKENDS, help=f"default {d.backend}")
    p.add_argument("--address", help="with --backend ray: the cluster (default: start Ray locally)")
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
        horizon=args.horizon, recover_tilt=args.recover_tilt, workers=args.workers,
        backend=args.backend, impulse_bins=args.impulse_bins, phase_bins=args.phase_bins)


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
    if gait and not args.reference_only:
        raise UsageError("--gait sets the reference's gait: it goes with --reference-only")
    specs = [PolicySpec(REFERENCE_LABEL, gait=gait)] if args.reference_only else []
    names = [Path(p).name for p in args.run_dirs]
    for path, name in zip(args.run_dirs, names, strict=True):
        label = name if names.count(name) == 1 and name != REFERENCE_LABEL else str(path)
        specs.append(PolicySpec(label, str(path)))
    if not specs:
        raise UsageError("give one or more RUN_DIRs, --reference-only, or both")
    if len({s.label for s in specs}) != len(specs):
        raise UsageError(f"a run folder is given twice: {' '.join(map(str, args.run_dirs))}")
    return specs


def _validate_policy(policy: PolicySpec, settings: MonteCarloConfig) -> None:
    if policy.run_dir is not None:
        from drake_ferl.policy_io import load_policy

        load_policy(policy.run_dir)  # a missing model or normalisation is a UsageError
    gait = policy_scenario(policy).gait
    end = (push_cycle(gait) + 1) * gait.period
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


def _finish(out: Path, settings: MonteCarloConfig) -> None:
    summary = summarize(read_records(out / RECORDS_FILE), settings)
    write_json(out / SUMMARY_FILE, summary)
    write_plots(summary, out)
    print(f"{'policy':<24} {'trials':>6} {'survived':>8} {'95 % interval':>15} {'recover s':>9}")
    for label, s in summary["policies"].items():
        stats = s["survival"]
        interval = (f"[{stats['ci95'][0]:.0%}, {stats['ci95'][1]:.0%}]" if stats["ci95"] else "-")
        survived = f"{stats['p']:.0%}" if stats["p"] is not None else "-"
        recover = f"{s['mean_recover_time']:.2f}" if s["mean_recover_time"] is not None else "-"
        print(f"{label:<24} {s['trials']:>6} {survived:>8} {interval:>15} {recover:>9}")
    print(f"wrote {out / SUMMARY_FILE}, {out / IMPULSE_PLOT}, {out / PHASE_DIRECTION_PLOT}")


def _montecarlo(args: argparse.Namespace) -> int:
    policies = _policies(args)
    stored = _stored_settings(args.out) if (args.resume or args.replay is not None) else None
    settings = _settings(args, stored or MonteCarloConfig())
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
        _finish(args.out, settings)
        return 130
    finally:
        for number, handler in previous.items():
            signal.signal(number, handler)
        bar.close()
        writer.close()
    _finish(args.out, settings)
    return 0



def main(argv: list[str] | None = None) -> int:
    return run_main(_montecarlo, _parser(), argv)


if __name__ == "__main__":
    # Run the importable module's main, so that worker processes and Ray tasks unpickle
    # drake_ferl.montecarlo's functions (and their per-process diagram cache), not __main__'s.
    import drake_ferl.montecarlo as _module

    sys.exit(_module.main())
