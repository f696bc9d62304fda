"""Measurable gait quality (the paper's section III-A shows only pictures).

``record_gait`` rolls a policy (or the reference alone) out in the closed-loop diagram and
samples it at every plant step (5 ms): joint positions, the commanded and the reference joint
positions, the net joint torques, the trunk's pose and rates, each sole's height and each
foot's normal contact force. ``gait_metrics`` turns a recording into named numbers:

- ``reference_correlation``: Pearson correlation of each joint's trajectory with the reference
  gait's (the gait of the run's scenario, also for plain RL, which never sees it), and the mean
  over the 10 joints. 1 is the reference's shape; zero lag, so a gait with another rhythm
  scores low. A capture-step reference (``control.capture_step``) is feedback: it moves its
  footholds and, with step timing, runs on its own clock, so there the reference is its own
  ``q_ref`` output as the adder received it.
- ``duty_factor``: fraction of time each foot bears more than ``CONTACT_FORCE`` newtons;
  ``duty_factor_asymmetry`` = |left - right|.
- ``range_symmetry_index``: mean over the five joint pairs of |ROM_left - ROM_right| /
  mean(ROM), with ROM the 5-95 % range of the joint's position (0: symmetric).
- trunk oscillation: standard deviations of roll, pitch (deg) and height (mm), and the RMS of
  the trunk's angular velocity (rad/s).
- ``foot_clearance``: mean over swings (contiguous runs without contact, at least
  ``MIN_SWING`` long) of the sole's highest point above the walking surface (mm).
- shaking: ``command_step_mean``, the mean |q_cmd(k) - q_cmd(k-1)| per control step (rad),
  and ``command_high_frequency_fraction``, the fraction of the commands' power (mean removed)
  above ``HIGH_FREQUENCY`` Hz, at the control rate, mean over joints. The default gait's
  fundamental is 1.45 Hz (0.69 s cycle), so 5 Hz is above its third harmonic.
- torques: the peak |tau| of any joint against the servo limit, the RMS, and the fraction of
  samples in which some joint is at >= 99 % of its limit.
- joint speeds: the peak |qdot| of any joint against the servo's no-load speed (the SDF's
  velocity limit), and ``joint_speed_over_limit_fraction``, the fraction of samples in which
  some joint moves faster than its limit. The simulated servo is a PD with an effort limit
  and does not cap speed, so a simulated gait can move joints faster than the real servo can.

Metrics use the window from one gait cycle after the start-up ramp to the horizon (or the
fall). A run that falls before two cycles of that window has ``valid`` false.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys
from pathlib import Path

import numpy as np

from drake_ferl.cli import (
    TORQUE_SPEED_SERVO_HELP,
    UsageError,
    require_at_least,
    run_main,
    write_csv,
    write_json,
)
from drake_ferl.config_io import atomic_write_text, with_overrides
from drake_ferl.diagram import FerlDiagram, build_closed_loop
from drake_ferl.evaluate import policies_under_test
from drake_ferl.rewards import SATURATED
from drake_ferl.robot import LEG_JOINTS, SIDES, joint_name
from drake_ferl.rollout import UNSCORED, Rollout, episode_step, trunk_state
from drake_ferl.systems.capture_reference import CaptureStepReference
from drake_ferl.systems.pusher import Push
from drake_ferl.terrain import ground_height

CONTACT_FORCE = 0.5  # N: a foot bears weight above this (the robot weighs 14.3 N)
MIN_SWING = 0.05  # s: shorter contact gaps are chatter, not swings
HIGH_FREQUENCY = 5.0  # Hz


@dataclasses.dataclass
class GaitRecording:
    """One rollout sampled at every plant step (arrays have one row per sample)."""

    time: np.ndarray  # (N,)
    q: np.ndarray  # (N, 10) joint positions, SDF joint order
    qdot: np.ndarray  # (N, 10) joint velocities (rad/s), from the plant's state
    q_cmd: np.ndarray  # (N, 10) commanded joint positions (the adder's output)
    q_ref: np.ndarray  # (N, 10) the reference gait at the sample times (for a capture-step
    # reference, which moves its footholds and may run on its own clock, its q_ref output)
    torque: np.ndarray  # (N, 10) net joint torques (the servos' PD, clamped)
    trunk_position: np.ndarray  # (N, 3)
    trunk_rpy: np.ndarray  # (N, 3) roll, pitch, yaw (rad)
    trunk_angular_velocity: np.ndarray  # (N, 3)
    sole_clearance: np.ndarray  # (N, 2) lowest contact point above the surface, left/right (m)
    foot_force: np.ndarray  # (N, 2) normal contact force, left/right (N)
    plant_positions: np.ndarray  # (N, nq) the plant's generalized positions, for pictures
    fall_time: float | None
    control_period: float
    start_time: float  # start of the metrics window (one cycle after the ramp)
    effort_limit: np.ndarray  # (10,)
    velocity_limit: np.ndarray  # (10,) rad/s
    joint_names: tuple[str, ...]
    simulator_error: str | None = None  # the recording ended at a step Drake could not simulate


class _FootProbe:
    """Each foot's lowest contact-sphere point and its normal contact force."""

    def __init__(self, ferl: FerlDiagram) -> None:
        from pydrake.geometry import Sphere

        plant = ferl.plant
        inspector = ferl.scene_graph.model_inspector()
        self.plant = plant
        self.bodies = []
        self.spheres = []
        for side in SIDES:
            foot = plant.GetJointByName(joint_name(side, "foot_roll"), ferl.model).child_body()
            centres, radii = [], []
            for gid in plant.GetCollisionGeometriesForBody(foot):
                shape = inspector.GetShape(gid)
                if isinstance(shape, Sphere):
                    centres.append(inspector.GetPoseInFrame(gid).translation())
                    radii.append(shape.radius())
            self.bodies.append(foot)
            self.spheres.append((np.array(centres), np.array(radii)))
        self.body_index = {b.index(): i for i, b in enumerate(self.bodies)}

    def lowest_points(self, plant_context) -> np.ndarray:
        """(2, 3): per foot, the world point of the lowest sphere bottom."""
        points = np.empty((2, 3))
        for i, (foot, (centres, radii)) in enumerate(zip(self.bodies, self.spheres, strict=True)):
            X_WF = self.plant.EvalBodyPoseInWorld(plant_context, foot)
            world = X_WF.multiply(centres.T).T
            bottoms = world[:, 2] - radii
            k = int(np.argmin(bottoms))
            points[i] = [world[k, 0], world[k, 1], bottoms[k]]
        return points

    def normal_forces(self, plant_context) -> np.ndarray:
        results = self.plant.get_contact_results_output_port().Eval(plant_context)
        forces = np.zeros(2)
        for i in range(results.num_point_pair_contacts()):
            info = results.point_pair_contact_info(i)
            for index in (info.bodyA_index(), info.bodyB_index()):
                if index in self.body_index:
                    forces[self.body_index[index]] += abs(info.contact_force()[2])
        return forces


def walk_alone(scenario, policy, include_phase: bool, seconds: float, seed: int,
               meshcat=None, html: Path | None = None,
               html_seconds: float | None = None) -> tuple[GaitRecording, dict]:
    """``policy`` (or the reference alone, None) on ``scenario`` without pushes for ``seconds``
    from the initial-state noise of ``seed``: the recording and its ``gait_metrics``. What
    the CLI measures for each policy, and ``promote --max-saturation`` for each checkpoint."""
    ferl = build_closed_loop(scenario, policy, include_phase=include_phase,
                             include_pusher=False, meshcat=meshcat)
    rec = record_gait(ferl, seconds, np.random.default_rng(seed), meshcat=meshcat, html=html,
                      html_seconds=html_seconds)
    return rec, gait_metrics(rec, scenario.gait.period)


def record_gait(ferl: FerlDiagram, seconds: float, rng: np.random.Generator,
                pushes: tuple[Push, ...] = (), meshcat=None, html: Path | None = None,
                html_seconds: float | None = None) -> GaitRecording:
    """Roll ``ferl`` out from rest for ``seconds`` (stopping at a fall), sampling every plant
    step. With ``meshcat`` (the one the diagram was built with), also write the replay of its
    first ``html_seconds`` (default all) to ``html``."""
    rollout = Rollout(ferl)
    rollout.reset(rng, pushes)
    plant, sim = ferl.plant, ferl.scenario.sim
    plant_context = plant.GetMyContextFromRoot(rollout.context)
    adder_context = ferl.adder.GetMyContextFromRoot(rollout.context)
    probe = _FootProbe(ferl)
    n = ferl.robot.num_joints
    joints = [plant.GetJointByName(name, ferl.model) for name in ferl.robot.joint_names]
    q_index = np.array([j.position_start() for j in joints])
    v_index = np.array([j.velocity_start() for j in joints])
    h = sim.time_step
    steps = int(round(seconds / h))
    rows: dict[str, list] = {k: [] for k in ("time", "q", "qdot", "q_cmd", "q_ref", "torque",
                                             "position", "rpy", "omega", "sole", "force",
                                             "positions")}
    # The capture-step reference is feedback (its footholds and clock follow the trunk), so the
    # gait's function of time is not what the adder received: record its output instead.
    feedback_reference = isinstance(ferl.reference, CaptureStepReference)
    reference_context = (ferl.reference.GetMyContextFromRoot(rollout.context)
                         if feedback_reference else None)
    if meshcat is not None:
        ferl.visualizer.StartRecording()
    fall_time = None
    simulator_error = None
    state = trunk_state(ferl, rollout.context)
    for k in range(steps + 1):
        fell = False
        if k > 0:  # one plant step at a time, judged as every episode step is
            outcome = episode_step(ferl, rollout.simulator, k * h, UNSCORED, steps - k)
            if outcome.simulator_error is not None:
                simulator_error = outcome.simulator_error
                break
            state, fell = outcome.state, outcome.fell
        positions = plant.GetPositions(plant_context)
        lowest = probe.lowest_points(plant_context)
        rows["time"].append(rollout.context.get_time())
        rows["q"].append(positions[q_index])
        rows["qdot"].append(plant.GetVelocities(plant_context)[v_index])
        rows["q_cmd"].append(ferl.adder.desired_state_port.Eval(adder_context)[:n])
        if feedback_reference:
            rows["q_ref"].append(ferl.reference.q_ref_port.Eval(reference_context))
        rows["torque"].append(plant.get_net_actuation_output_port().Eval(plant_context))
        rows["position"].append(state.position)
        rows["rpy"].append(state.roll_pitch_yaw)
        rows["omega"].append(state.angular_velocity)
        rows["sole"].append(lowest[:, 2] - ground_height(lowest[:, 0], sim))
        rows["force"].append(probe.normal_forces(plant_context))
        rows["positions"].append(positions)
        if fell:
            fall_time = rollout.context.get_time()
            break
        if meshcat is not None and html_seconds is not None and k * h >= html_seconds - 1e-9:
            ferl.visualizer.StopRecording()
    if meshcat is not None:
        ferl.visualizer.StopRecording()
        ferl.visualizer.PublishRecording()
        if html is not None:
            atomic_write_text(html, meshcat.StaticHtml())
    time = np.array(rows["time"])
    gait = ferl.gait
    q_ref = np.array(rows["q_ref"]) if feedback_reference else np.array(gait.joint_reference(time))
    return GaitRecording(
        time=time, q=np.array(rows["q"]), qdot=np.array(rows["qdot"]), q_cmd=np.array(rows["q_cmd"]),
        q_ref=q_ref, torque=np.array(rows["torque"]),
        trunk_position=np.array(rows["position"]), trunk_rpy=np.array(rows["rpy"]),
        trunk_angular_velocity=np.array(rows["omega"]), sole_clearance=np.array(rows["sole"]),
        foot_force=np.array(rows["force"]), plant_positions=np.array(rows["positions"]),
        fall_time=fall_time, control_period=sim.control_period,
        start_time=gait.periodic_from() + gait.config.period,
        effort_limit=ferl.robot.effort_limit, velocity_limit=ferl.robot.velocity_limit,
        joint_names=ferl.robot.joint_names,
        simulator_error=simulator_error)


# --- metrics --------------------------------------------------------------------------------

def _correlation(a: np.ndarray, b: np.ndarray) -> float:
    a, b = a - a.mean(), b - b.mean()
    norm = math.sqrt(float(a @ a) * float(b @ b))
    return float(a @ b / norm) if norm > 0 else math.nan


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """[start, stop) index ranges where ``mask`` is true."""
    edges = np.diff(np.concatenate([[0], mask.astype(int), [0]]))
    return list(zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1), strict=True))


def high_frequency_fraction(signal: np.ndarray, rate: float, cutoff: float) -> float:
    """Fraction of the power of ``signal`` (mean removed) above ``cutoff`` Hz."""
    centred = signal - signal.mean()
    power = np.abs(np.fft.rfft(centred)) ** 2
    frequency = np.fft.rfftfreq(len(centred), d=1.0 / rate)
    total = float(power[1:].sum())
    return float(power[frequency > cutoff].sum() / total) if total > 0 else 0.0


def gait_metrics(rec: GaitRecording, period: float) -> dict:
    """The named gait-quality numbers of a recording (see the module docstring)."""
    end = rec.fall_time if rec.fall_time is not None else rec.time[-1]
    window = (rec.time >= rec.start_time - 1e-9) & (rec.time <= end + 1e-9)
    seconds = float(end - rec.start_time)
    out: dict = {"survived": rec.fall_time is None and rec.simulator_error is None,
                 "fall_time": rec.fall_time, "window": [float(rec.start_time), float(end)],
                 "valid": bool(seconds >= 2 * period and window.sum() > 10)}
    if rec.simulator_error is not None:
        out["simulator_error"] = rec.simulator_error
    if not out["valid"]:
        return out
    h = float(np.median(np.diff(rec.time)))
    stride = max(1, int(round(rec.control_period / h)))  # control-rate samples
    q, q_ref, q_cmd = rec.q[window], rec.q_ref[window], rec.q_cmd[window]
    names = rec.joint_names
    per_joint = {name: _correlation(q[:, j], q_ref[:, j]) for j, name in enumerate(names)}
    out["reference_correlation"] = float(np.nanmean(list(per_joint.values())))
    out["reference_correlation_per_joint"] = per_joint

    contact = rec.foot_force[window] > CONTACT_FORCE
    duty = contact.mean(axis=0)
    out["duty_factor"] = {"left": float(duty[0]), "right": float(duty[1])}
    out["duty_factor_mean"] = float(duty.mean())
    out["duty_factor_asymmetry"] = float(abs(duty[0] - duty[1]))
    rom = np.percentile(q, 95, axis=0) - np.percentile(q, 5, axis=0)
    index = []
    for joint in LEG_JOINTS:
        left, right = (rom[names.index(joint_name(side, joint))] for side in SIDES)
        mean = 0.5 * (left + right)
        if mean > 1e-6:
            index.append(abs(left - right) / mean)
    out["range_symmetry_index"] = float(np.mean(index)) if index else math.nan

    rpy = np.degrees(rec.trunk_rpy[window])
    out["trunk_roll_std_deg"] = float(rpy[:, 0].std())
    out["trunk_pitch_std_deg"] = float(rpy[:, 1].std())
    out["trunk_height_std_mm"] = float(1e3 * rec.trunk_position[window, 2].std())
    omega = rec.trunk_angular_velocity[window]
    out["trunk_angular_rate_rms"] = float(np.sqrt(np.mean(np.sum(omega ** 2, axis=1))))

    clearances, swings = [], 0
    min_samples = max(2, int(round(MIN_SWING / h)))
    for foot in range(2):
        for start, stop in _runs(~contact[:, foot]):
            if stop - start >= min_samples and start > 0 and stop < len(contact):
                clearances.append(float(rec.sole_clearance[window][start:stop, foot].max()))
                swings += 1
    out["swings"] = swings
    out["swings_per_second"] = swings / seconds  # both feet: twice the cycle frequency
    out["foot_clearance_mm"] = float(1e3 * np.mean(clearances)) if clearances else 0.0

    commands = q_cmd[::stride]
    out["command_step_mean"] = float(np.abs(np.diff(commands, axis=0)).mean())
    rate = 1.0 / (h * stride)
    out["command_high_frequency_fraction"] = float(np.mean(
        [high_frequency_fraction(commands[:, j], rate, HIGH_FREQUENCY)
         for j in range(commands.shape[1])]))

    torque = np.abs(rec.torque[window])
    out["torque_peak"] = float(torque.max())
    out["torque_peak_joint"] = names[int(np.argmax(torque.max(axis=0)))]
    out["torque_limit"] = float(rec.effort_limit.min())
    out["torque_peak_fraction"] = float((torque / rec.effort_limit).max())
    out["torque_rms"] = float(np.sqrt(np.mean(torque ** 2)))
    out["torque_saturated_fraction"] = float(
        np.mean((torque >= SATURATED * rec.effort_limit).any(axis=1)))

    speed = np.abs(rec.qdot[window])
    out["joint_speed_peak"] = float(speed.max())
    out["joint_speed_peak_joint"] = names[int(np.argmax(speed.max(axis=0)))]
    out["joint_speed_limit"] = float(rec.velocity_limit.min())
    out["joint_speed_over_limit_fraction"] = float(
        np.mean((speed > rec.velocity_limit).any(axis=1)))

    position = rec.trunk_position[window]
    out["mean_vx"] = float((position[-1, 0] - position[0, 0]) / seconds)
    out["lateral_drift"] = float(abs(position[-1, 1] - position[0, 1]))
    return out


# --- the command ----------------------------------------------------------------------------

SUMMARY_FILE = "gait_quality.json"
TABLE_FILE = "gait_quality.csv"
TABLE_COLUMNS = ("reference_correlation", "duty_factor_mean", "duty_factor_asymmetry",
                 "range_symmetry_index", "trunk_roll_std_deg", "trunk_pitch_std_deg",
                 "trunk_height_std_mm", "trunk_angular_rate_rms", "foot_clearance_mm",
                 "swings_per_second", "command_step_mean", "command_high_frequency_fraction",
                 "torque_peak", "torque_peak_fraction", "torque_rms", "torque_saturated_fraction",
                 "joint_speed_peak", "joint_speed_over_limit_fraction", "mean_vx", "lateral_drift")


@dataclasses.dataclass(frozen=True)
class GaitQualityConfig:
    seconds: float = 10.0  # rollout horizon
    seed: int = 1000  # initial-state noise, as evaluate's first episode
    frames: int = 8  # snapshots per strip, spread over one gait cycle
    html_seconds: float = 4.0  # Meshcat replay length (0: none); ~0.7 MB per second


def strip_times(rec: GaitRecording, period: float, frames: int) -> np.ndarray:
    """``frames`` times over one gait cycle, two cycles into the metrics window (earlier when
    the run fell before that)."""
    end = rec.fall_time if rec.fall_time is not None else rec.time[-1]
    start = max(0.0, min(rec.start_time + 2 * period, end - period))
    return start + np.arange(frames) * period / frames


def _parser() -> argparse.ArgumentParser:
    d = GaitQualityConfig()
    p = argparse.ArgumentParser(prog="python -m drake_ferl.gait_quality",
                                description="gait-quality metrics, a snapshot strip and a Meshcat "
                                            "replay for each policy")
    p.add_argument("run_dirs", type=Path, nargs="*", metavar="RUN_DIR")
    p.add_argument("--reference-only", action="store_true", help="also the reference alone (w = 0)")
    p.add_argument("--gait", type=Path, metavar="FILE.yaml", help="with --reference-only: the gait")
    p.add_argument("--torque-speed-servo", action="store_true", help=TORQUE_SPEED_SERVO_HELP)
    p.add_argument("--task", choices=("walk", "stairs"), default="walk",
                   help="with --reference-only: the terrain (default walk)")
    p.add_argument("--out", type=Path, required=True, help="one folder per policy, and the table")
    p.add_argument("--seconds", type=float, help=f"rollout horizon (default {d.seconds:g} s)")
    p.add_argument("--seed", type=int, help=f"initial-state noise seed (default {d.seed})")
    p.add_argument("--frames", type=int, help=f"snapshots per strip (default {d.frames})")
    p.add_argument("--html-seconds", type=float,
                   help=f"Meshcat replay length, 0 for none (default {d.html_seconds:g} s)")
    return p


def _gait_quality(args: argparse.Namespace) -> int:
    from drake_ferl.snapshots import render_strip  # VTK: only when pictures are made

    settings = with_overrides(GaitQualityConfig(), seconds=args.seconds, seed=args.seed,
                              frames=args.frames, html_seconds=args.html_seconds)
    if settings.seconds <= 0:
        raise UsageError(f"--seconds must be > 0, got {settings.seconds}")
    require_at_least(settings.frames, 1, "--frames")
    if not 0 <= settings.html_seconds <= settings.seconds:
        raise UsageError(f"--html-seconds must be in [0, --seconds], got {settings.html_seconds}")
    policies = policies_under_test(args.run_dirs, reference_only=args.reference_only,
                                   gait=args.gait, task=args.task,
                                   torque_speed_servo=args.torque_speed_servo)
    summary = {"settings": dataclasses.asdict(settings), "policies": {}}
    for under_test in policies:
        label, scenario = under_test.label, under_test.scenario
        policy, include_phase = under_test.act, under_test.include_phase
        meshcat = None
        if settings.html_seconds > 0:
            from drake_ferl.viewer import start_meshcat

            meshcat = start_meshcat()
        folder = args.out / label
        rec, metrics = walk_alone(scenario, policy, include_phase, settings.seconds,
                                  settings.seed, meshcat=meshcat,
                                  html=folder / "replay.html" if meshcat else None,
                                  html_seconds=settings.html_seconds)
        write_json(folder / "metrics.json", metrics)
        times = strip_times(rec, scenario.gait.period, settings.frames)
        index = np.minimum(np.searchsorted(rec.time, times - 1e-9), len(rec.time) - 1)
        render_strip(scenario.sim, [rec.plant_positions[i] for i in index], rec.time[index],
                     folder / "strip.png", title=_title(label, scenario, metrics))
        summary["policies"][label] = metrics
        print(_line(label, metrics))
    write_json(args.out / SUMMARY_FILE, summary)
    labels = list(summary["policies"])
    rows = {c: np.array([summary["policies"][k].get(c, np.nan) for k in labels], dtype=float)
            for c in TABLE_COLUMNS}
    write_csv(args.out / TABLE_FILE, {"policy_index": np.arange(len(labels)), **rows})
    atomic_write_text(args.out / "policies.txt", "\n".join(labels) + "\n")
    print(f"wrote {args.out}/{{{SUMMARY_FILE},{TABLE_FILE}}} and one folder per policy")
    return 0


def _title(label: str, scenario, metrics: dict) -> str:
    control = scenario.control
    kind = f"FERL w = {control.weight:g}" if control.reference else "plain RL"
    if label == "reference":
        kind = "reference alone (w = 0)"
    if not metrics["survived"]:
        return f"{label}: {kind}; fell at {metrics['fall_time']:.2f} s"
    if "mean_vx" not in metrics:  # a rollout too short for the gait metrics
        return f"{label}: {kind}; stayed up"
    return f"{label}: {kind}; stayed up, {metrics['mean_vx']:.3f} m/s forward"


def _line(label: str, m: dict) -> str:
    if not m["valid"]:
        if m.get("fall_time") is None:
            return f"{label}: stayed up, but the rollout is too short for gait metrics"
        return f"{label}: fell at {m['fall_time']:.2f} s, too early for gait metrics"

    def f(name: str, spec: str) -> str:  # a metric that the rollout could not give: n/a
        return "n/a" if m.get(name) is None else format(m[name], spec)

    return (f"{label}: correlation {f('reference_correlation', '.2f')}, duty "
            f"{f('duty_factor_mean', '.2f')} (asym {f('duty_factor_asymmetry', '.2f')}), clearance "
            f"{f('foot_clearance_mm', '.1f')} mm, |dq_cmd| {f('command_step_mean', '.4f')} rad, "
            f"HF {f('command_high_frequency_fraction', '.3f')}, peak torque "
            f"{f('torque_peak', '.2f')} N m ({f('torque_peak_fraction', '.0%')}), peak joint speed "
            f"{f('joint_speed_peak', '.2f')} rad/s (over the servo's "
            f"{f('joint_speed_limit', '.2f')}: {f('joint_speed_over_limit_fraction', '.1%')})")


def main(argv: list[str] | None = None) -> int:
    return run_main(_gait_quality, _parser(), argv)


if __name__ == "__main__":
    sys.exit(main())
