"""``python -m drake_ferl.feasibility``: is a reference gait physically feasible for the KHR-3HV?

One gait cycle after the start-up ramp (the part that repeats, ``SinusoidalGait.periodic_from``)
is sampled densely and checked against the robot model in Drake:

- ``reach``: every ankle target is reachable by the paper's IK (``kinematics.leg_ik``).
  Margin: how far (mm) the worst target lies inside the leg's reach.
- ``kinematics``: every joint reference is inside its SDF joint limit. Margin: the smallest
  distance to a limit (rad; degrees too). It fails as well when a target is out of reach,
  since those samples have no joint reference.
- ``joint_rates``: |qdot_ref| stays under each joint's SDF velocity limit. Margin in rad/s.
- ``balance``: the zero-moment point stays inside the support polygon of the feet on the
  ground (the convex hull of both soles in double support). Margin: signed distance to the
  polygon's edge in mm, positive inside.
- ``effort``: the joint torques of whole-body inverse dynamics stay under each joint's SDF
  effort limit. Margin in N m.
- ``contact``: the feet never need to pull on the ground: the normal force of every loaded
  foot stays positive. Margin: the smallest normal force (N).
- ``clearance``: no contact point of a swinging sole goes below the ground. Margin: its lowest
  height (mm, plus a 1 um tolerance; at best about 0, as each swing starts on the ground). The
  paper's swing keeps it by construction; ``gait.swing_space: joint`` does not.
- ``walks_alone`` (the command line adds it; ``with_walk_check`` in code): the reference played
  alone in the simulator stays up for ``--walk-seconds`` from each of ``--walk-seeds`` seeds
  (``drake_ferl.walk_alone``). The seven checks above judge the nominal motion; this one judges
  whether the simulated robot actually follows it without falling. Margin: trunk tilt to the
  fall threshold (rad).
- ``walks_alone_mujoco`` (``--mujoco-walk``, beyond the paper): the same walk in MuJoCo, the
  second simulator (``drake_ferl.walk_alone_mujoco``): a reference that walks under one
  contact model only is no reference for the real robot. Margin: the first fall's time less
  the horizon (s).

How the motion is posed (``gait_posing``): each stance sole is fixed flat where it touched
down, and a level trunk is placed so that the stance ankles stay still; velocities and
accelerations are central differences over the periodic sample grid. Each check is one object
in ``feasibility_checks`` (``walks_alone`` in ``walk_alone``).

Dynamics: Drake's inverse dynamics (gravity included) gives the generalized forces the motion
needs. The trunk's six floating-base rows have no actuator, so the ground's wrenches at the
stance soles must supply them; in double support the split between the feet is the one that
needs the smallest joint torques (``whole_body.solve_contact_wrenches``), among the splits in
which every loaded foot pushes on the ground. The joint torques follow from the leg rows.
The ZMP is the centre of pressure of those ground wrenches (the exact multibody ZMP of the
motion, which does not depend on the split); ``zmp_model="cart_table"`` uses the cart-table
ZMP of Drake's CoM (``CalcCenterOfMassPositionInWorld``) instead. Both are always reported.

Times in the report are seconds into the sampled cycle, which starts at a left touchdown
(the start of the double support with the left foot in front).
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time as _time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from drake_ferl.checks import CheckResult, describe
from drake_ferl.cli import UsageError, check_output_dir, check_writable, run_main, write_json
from drake_ferl.config import CaptureStepConfig, GaitConfig
from drake_ferl.config_io import load_config, to_dict
from drake_ferl.feasibility_checks import (
    DYNAMIC_CHECKS,
    KINEMATIC_CHECKS,
    ZMP_MODELS,
    SampledCycle,
    swing_sole_low,
)
from drake_ferl.gait import SinusoidalGait
from drake_ferl.gait_posing import (
    joint_references,
    pose_cycle,
    reach_margin,
    stance_soles,
    support_polygon,
)
from drake_ferl.robot import RobotModel, load_robot
from drake_ferl.walk_alone import DEFAULT_SECONDS as WALK_SECONDS
from drake_ferl.walk_alone import DEFAULT_SEEDS as WALK_SEEDS
from drake_ferl.whole_body import WholeBodyModel, whole_body_model
from drake_ferl.zmp import signed_distance

SUPPORTS = ("contacts", "outline")
DEFAULT_SAMPLES = 400
MIN_SAMPLES = 40


@dataclasses.dataclass(frozen=True)
class CycleTrace:
    """The sampled cycle: what the checks saw, for plots and for the optimiser's diagnostics.

    Arrays have one row per sample; quantities that need every sample to be reachable
    (rates, poses, dynamics) are None when some are not.
    """

    time: np.ndarray  # (N,) s into the cycle
    gait_time: np.ndarray  # (N,) s since the gait started
    stance: np.ndarray  # (N, 2) bool, [left, right] sole on the ground
    q: np.ndarray  # (N, 10) joint references, NaN where a target is unreachable
    reach_margin: np.ndarray  # (N, 2) m, per leg
    qdot: np.ndarray | None = None  # (N, 10) rad/s, the reference's rates
    p_WT: np.ndarray | None = None  # (N, 3) trunk origin in the world
    com: np.ndarray | None = None  # (N, 3) centre of mass in the world
    zmp: np.ndarray | None = None  # (N, 2) multibody ZMP
    zmp_cart_table: np.ndarray | None = None  # (N, 2)
    support: list[np.ndarray] | None = None  # per sample, the support polygon (m, 2) CCW
    balance_margin: np.ndarray | None = None  # (N,) m, of the ZMP model the verdict uses
    torque: np.ndarray | None = None  # (N, 10) N m
    normal_force: np.ndarray | None = None  # (N, 2) N, [left, right]; 0 for an unloaded foot
    wrench: np.ndarray | None = None  # (N, 2, 6) ground wrench [torque; force] at each sole
    # centre, in the world (zero for an unloaded foot)
    sole_centers: np.ndarray | None = None  # (N, 2, 3) the points the wrenches act at
    sole_points: np.ndarray | None = None  # (N, 2, k, 3) contact points of both soles, world
    v: np.ndarray | None = None  # (N, nv) the posed generalized velocities (Drake's order)
    vdot: np.ndarray | None = None  # (N, nv) and accelerations


@dataclasses.dataclass(frozen=True)
class FeasibilityReport:
    """All checks of one gait; ``feasible`` only if every check passes."""

    config: GaitConfig
    checks: dict[str, CheckResult]
    trace: CycleTrace
    samples: int
    cycle_start: float  # s, gait time of the sampled cycle's first sample
    zmp_model: str
    support: str
    seconds: float  # wall-clock time the check took
    robot: RobotModel | None = dataclasses.field(repr=False, default=None)  # the model checked

    @property
    def feasible(self) -> bool:
        return all(c.feasible for c in self.checks.values())

    @property
    def failed(self) -> list[str]:
        return [name for name, c in self.checks.items() if not c.feasible]

    def to_dict(self) -> dict[str, Any]:
        """The JSON form: one key per check, plus the overall verdict and the set-up."""
        data: dict[str, Any] = {"feasible": self.feasible, "failed": self.failed}
        data.update({name: check.to_dict() for name, check in self.checks.items()})
        data.update({
            "gait": to_dict(self.config), "nominal_speed": self.config.nominal_speed,
            "samples": self.samples, "cycle_start": self.cycle_start,
            "period": self.config.period, "zmp_model": self.zmp_model, "support": self.support,
            "seconds": self.seconds,
            "time_origin": "worst_time is seconds into the sampled cycle, which starts at a "
                           "left touchdown (cycle_start is that moment's gait time)",
        })
        return _json_safe(data)

    def summary(self) -> str:
        """The printed report: one line per check and the overall verdict."""
        c = self.config
        lines = [
            f"gait: period {c.period} s, step {c.step_length} m, lift {c.step_height} m, "
            f"sway {c.sway_amplitude} m, crouch {c.stance_height} m, double support "
            f"{c.double_support_ratio} (nominal {c.nominal_speed:.3f} m/s)",
            f"{self.samples} samples over one cycle from t = {self.cycle_start:.3f} s (a left "
            f"touchdown); ZMP model {self.zmp_model}, support polygon of the sole "
            f"{'contact points' if self.support == 'contacts' else 'outlines'}",
        ]
        width = max(12, *(len(name) for name in self.checks))
        for name, check in self.checks.items():
            verdict = "PASS" if check.feasible else "FAIL"
            lines.append(f"  {name:<{width}} {verdict}  {describe(check)}")
        lines.append("overall: " + ("FEASIBLE" if self.feasible
                                    else f"INFEASIBLE ({', '.join(self.failed)})"))
        lines.append(f"({self.seconds:.2f} s)")
        return "\n".join(lines)


def with_walk_check(report: FeasibilityReport, seconds: float = WALK_SECONDS,
                    seeds: Sequence[int] = WALK_SEEDS, torque_speed_servo: bool = False,
                    capture_step: CaptureStepConfig | None = None,
                    mujoco: bool = False) -> FeasibilityReport:
    """The report plus the simulated ``walks_alone`` check (drake_ferl.walk_alone), on the
    torque-speed servo (``sim.servo_torque_speed``) when asked, and with ``capture_step`` the
    capture-step reference (a variant: the gait with its foothold feedback) instead of the
    time-based one. ``mujoco``: the same walk in MuJoCo too, as ``walks_alone_mujoco``
    (drake_ferl.walk_alone_mujoco)."""
    from drake_ferl.walk_alone import walking_scenario
    from drake_ferl.walk_alone_mujoco import walking_checks

    scenario = walking_scenario(capture_step, torque_speed_servo)
    results = {}
    for walk in walking_checks(mujoco):
        check = walk.run(report.config, seconds, tuple(seeds), scenario)
        results[check.name] = dataclasses.replace(check, extra={
            **check.extra, "torque_speed_servo": torque_speed_servo,
            "capture_step": (None if capture_step is None
                             else to_dict(scenario.control.capture_step))})
    return dataclasses.replace(report, checks={**report.checks, **results})


def _json_safe(value: Any) -> Any:
    """Plain JSON data: numpy scalars to Python numbers, NaN and infinities to None."""
    if isinstance(value, dict):
        return {k: _json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_safe(v) for v in value]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not np.isfinite(value):
        return None
    return value


def check_gait(config: GaitConfig, robot: RobotModel | None = None, samples: int = DEFAULT_SAMPLES,
               *, model: WholeBodyModel | None = None, zmp_model: str = "multibody",
               support: str = "contacts") -> FeasibilityReport:
    """Check one gait against the robot; see the module docstring for what each check means.

    ``model`` (a WholeBodyModel) is built once per SDF and cached when not given; pass one to
    reuse it explicitly. ``support="contacts"`` makes the support polygon of the points where
    the contact spheres touch the ground, ``"outline"`` of the soles' outer outline (the
    spheres' extent, 3 mm larger on every side). Unreachable targets make ``reach`` and
    ``kinematics`` fail and leave the checks that need the whole cycle not evaluated (and
    failed). Bad arguments raise ValueError.
    """
    start = _time.perf_counter()
    if zmp_model not in ZMP_MODELS:
        raise ValueError(f"zmp_model must be one of {ZMP_MODELS}, got {zmp_model!r}")
    if support not in SUPPORTS:
        raise ValueError(f"support must be one of {SUPPORTS}, got {support!r}")
    if samples < MIN_SAMPLES:
        raise ValueError(f"samples must be >= {MIN_SAMPLES} per cycle, got {samples}")
    if model is None:
        model = whole_body_model(robot.sdf_path if robot is not None else load_robot().sdf_path)
    robot = robot if robot is not None else model.robot
    gait = SinusoidalGait(config, robot, validate=False)
    period = config.period
    t = gait.sample_cycle(samples)
    t0 = float(t[0])
    paths = gait.foot_paths(t)
    stance = stance_soles(paths)
    q, reachable = joint_references(paths, robot)
    qdot_ref, reason = None, "some ankle targets are out of reach (see reach)"
    if reachable.all():
        try:  # the rates' central differences step 10 us either side of each sample
            q, qdot_ref = gait.reference_and_rates(t)  # the IK's, but for a joint-space swing
        except ValueError:
            reason = "the gait sits on the edge of reach: just beside a sample it is unreachable"
    margins = np.stack([reach_margin(paths.left, robot.legs["left"]),
                        reach_margin(paths.right, robot.legs["right"])], axis=1)
    cycle = SampledCycle(period, t - t0, stance, q, reachable, margins, robot, zmp_model=zmp_model)
    trace_base = dict(time=cycle.time, gait_time=t, stance=stance, q=q, reach_margin=margins)
    checks = {check.name: check.run(cycle) for check in KINEMATIC_CHECKS}
    if reachable.all() and qdot_ref is None:
        checks["reach"] = dataclasses.replace(checks["reach"], feasible=False)

    def report(trace: CycleTrace) -> FeasibilityReport:
        return FeasibilityReport(config, checks, trace, samples, t0, zmp_model, support,
                                 _time.perf_counter() - start, robot)

    if qdot_ref is None:
        checks.update({check.name: check.not_evaluated(reason) for check in DYNAMIC_CHECKS})
        return report(CycleTrace(**trace_base))

    # Pose the floating-base trajectory and differentiate it over the periodic grid.
    cyc = pose_cycle(gait, t, q, stance, model)
    posed, wrench, torque, loaded = cyc.posed, cyc.wrench, cyc.torque, cyc.loaded
    p_WT, slip, zmp, zmp_ct = cyc.p_WT, cyc.slip, cyc.zmp, cyc.zmp_cart_table
    normal = wrench[:, :, 5]
    points, centers = posed.sole_points, posed.sole_centers
    outline = support == "outline"
    polygons = [support_polygon(points[i], stance[i], model, outline) for i in range(samples)]
    # NaN where there is no ZMP: the ground would have to pull the robot down.
    margin_mb = np.array([signed_distance(zmp[i], polygons[i]) if np.isfinite(zmp[i]).all()
                          else np.nan for i in range(samples)])
    margin_ct = np.array([signed_distance(zmp_ct[i], polygons[i]) for i in range(samples)])
    used, other = (margin_mb, margin_ct) if zmp_model == "multibody" else (margin_ct, margin_mb)
    cycle = dataclasses.replace(
        cycle, qdot=qdot_ref, balance_margin=used, other_balance_margin=other, slip=slip,
        sole_height=float(np.abs(points[:, :, :, 2][stance]).max()), torque=torque,
        wrench=wrench, model=model, swing_sole_low=swing_sole_low(points, stance))
    checks.update({check.name: check.run(cycle) for check in DYNAMIC_CHECKS})
    return report(CycleTrace(**trace_base, qdot=qdot_ref, p_WT=p_WT, com=posed.com, zmp=zmp,
                             zmp_cart_table=zmp_ct, support=polygons, balance_margin=used,
                             torque=torque, normal_force=np.where(loaded, normal, 0.0),
                             wrench=wrench, sole_centers=centers, sole_points=points, v=posed.v,
                             vdot=posed.vdot))


def _main(args: argparse.Namespace) -> int:
    # outputs first: a verdict printed and then a traceback would read as "not feasible"
    if args.json:
        check_writable(args.json)
    if args.plots:
        check_output_dir(args.plots)
    if args.samples < MIN_SAMPLES:
        raise UsageError(f"--samples must be >= {MIN_SAMPLES}, got {args.samples}")
    config = load_config(GaitConfig, args.gait) if args.gait else GaitConfig()
    robot = load_robot(args.sdf) if args.sdf else load_robot()
    if args.walk_seconds < 0 or args.walk_seeds < 1:
        raise UsageError(f"--walk-seconds must be >= 0 and --walk-seeds >= 1, got "
                         f"{args.walk_seconds} and {args.walk_seeds}")
    stairs = _stairs_input(args)
    model = whole_body_model(robot.sdf_path)
    try:
        report = check_gait(config, robot, args.samples, model=model,
                            zmp_model=args.zmp.replace("-", "_"), support=args.support)
    except ValueError as error:  # the ZMP trunk plan cannot pose legs that are out of reach
        raise UsageError(f"gait {args.gait or '(default)'} cannot be checked: {error}") from None
    if stairs is not None:
        from drake_ferl.feasibility_stairs import check_stairs

        sim, plan = stairs
        print(f"on the flight: {sim.stairs.count} steps of {1e3 * sim.stairs.rise:g} mm rise and "
              f"{1e3 * sim.stairs.run:g} mm run from x = {sim.stairs.start_x} m; stairs plan "
              + (f"on ({to_dict(plan)})" if plan.enabled else "off (the paper's level feet)"))
        flight = check_stairs(config, plan, sim, model, args.clearance / 1e3)
        report = dataclasses.replace(report, checks={**report.checks, **flight})
    if args.torque_speed_servo and args.walk_seconds == 0:
        raise UsageError("--torque-speed-servo sets the servo of the walking check: it needs "
                         "--walk-seconds > 0")
    capture = None
    if args.capture_step is not None:
        if args.walk_seconds == 0:
            raise UsageError("--capture-step sets the reference of the walking check: it needs "
                             "--walk-seconds > 0")
        capture = load_config(CaptureStepConfig, args.capture_step)
    if args.mujoco_walk and args.walk_seconds == 0:
        raise UsageError("--mujoco-walk plays the walking check in MuJoCo too: it needs "
                         "--walk-seconds > 0")
    if args.walk_seconds > 0:
        report = with_walk_check(report, args.walk_seconds, range(args.walk_seeds),
                                 args.torque_speed_servo, capture, args.mujoco_walk)
    print(report.summary())
    if args.json:
        data = report.to_dict()
        data["gait_file"] = str(args.gait) if args.gait else None
        write_json(args.json, data)
        print(f"wrote {args.json}")
    if args.plots:
        from drake_ferl.feasibility_plots import plot_report  # matplotlib: only when asked

        for path in plot_report(report, args.plots):
            print(f"wrote {path}")
    return 0 if report.feasible else 1


def _stairs_input(args: argparse.Namespace):
    """(SimConfig on the stairs, StairsPlanConfig) for ``--task stairs``, else None; refuses
    stairs options without it."""
    from drake_ferl.config import SimConfig, StairsConfig, StairsPlanConfig
    from drake_ferl.config_io import with_overrides

    if args.task != "stairs":
        given = [name for name, value in (("--rise", args.rise), ("--stairs-plan", args.stairs_plan))
                 if value is not None]
        if given:
            raise UsageError(f"{' and '.join(given)} need --task stairs")
        return None
    if args.clearance < 0:
        raise UsageError(f"--clearance must be >= 0 mm, got {args.clearance}")
    stairs = StairsConfig() if args.rise is None else with_overrides(StairsConfig(), rise=args.rise)
    plan = StairsPlanConfig()
    if args.stairs_plan is not None:
        plan = with_overrides(load_config(StairsPlanConfig, args.stairs_plan), enabled=True)
    return SimConfig(terrain="stairs", stairs=stairs), plan


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m drake_ferl.feasibility",
        description="Check a reference gait's kinematics, joint rates, balance (ZMP), joint "
                    "torques and contact forces over one cycle. Exit status 0 when feasible, "
                    "1 when not, 2 on bad input.")
    parser.add_argument("--gait", type=Path, metavar="FILE.yaml",
                        help="gait parameters (any GaitConfig fields; default: the defaults)")
    parser.add_argument("--samples", type=int, default=DEFAULT_SAMPLES,
                        help=f"samples per cycle (default {DEFAULT_SAMPLES})")
    parser.add_argument("--zmp", choices=("multibody", "cart-table"), default="multibody",
                        help="ZMP model of the balance verdict (both are reported)")
    parser.add_argument("--support", choices=SUPPORTS, default="contacts",
                        help="support polygon of the soles' contact points or their outline")
    parser.add_argument("--json", type=Path, metavar="FILE", help="write the report as JSON")
    parser.add_argument("--plots", type=Path, metavar="DIR",
                        help="write zmp.png, torque.png and kinematics.png here")
    parser.add_argument("--sdf", type=Path, help="robot model (default: sdf/khr3hv.sdf)")
    parser.add_argument("--walk-seconds", type=float, default=WALK_SECONDS,
                        help="the walks_alone check: simulate the reference alone (w = 0) this "
                             f"long from each seed (default {WALK_SECONDS:g}; 0 skips it)")
    parser.add_argument("--walk-seeds", type=int, default=len(WALK_SEEDS),
                        help=f"rollouts of the walks_alone check, seeds 0..N-1 of the initial "
                             f"joint noise (default {len(WALK_SEEDS)})")
    parser.add_argument("--task", choices=("walk", "stairs"), default="walk",
                        help="stairs: also check the reference over the stairs task's flight "
                             "(footholds, swing clearance over each edge, torques with one foot "
                             "a riser higher; drake_ferl.feasibility_stairs)")
    parser.add_argument("--rise", type=float, metavar="M",
                        help="with --task stairs: the steps' rise [m] (default the task's 0.015)")
    parser.add_argument("--stairs-plan", type=Path, metavar="FILE.yaml",
                        help="with --task stairs: the stairs plan (control.stairs_plan fields) "
                             "the reference follows (default: none, the paper's level feet)")
    parser.add_argument("--torque-speed-servo", action="store_true",
                        help="the walking check on the servo's torque-speed line "
                             "(sim.servo_torque_speed, a variant)")
    parser.add_argument("--capture-step", type=Path, metavar="FILE.yaml",
                        help="the walking check on the capture-step reference (a variant): "
                             "control.capture_step fields, enabled whatever the file says")
    parser.add_argument("--mujoco-walk", action="store_true",
                        help="the walking check in MuJoCo too (walks_alone_mujoco; needs the "
                             "mujoco extra): the same reference, seeds and servo")
    parser.add_argument("--clearance", type=float, default=5.0, metavar="MM",
                        help="with --task stairs: the swing sole's least clearance over an edge "
                             "[mm] (default 5)")
    return run_main(_main, parser, argv)


if __name__ == "__main__":
    sys.exit(main())
