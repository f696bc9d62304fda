"""``python -m drake_ferl.push_bounds``: the largest push an ideal controller could recover from.

The bound is the capturability of the linear inverted pendulum (LIPM; Koolen et al., "Capturability-
based analysis and control of legged locomotion, Part 1", IJRR 2012), with this robot's numbers
read from the SDF, the paper's IK and the gait:

- The centre of mass at height z (Drake's CoM of the gait's standing pose, soles on the
  ground) gives omega = sqrt(g / z). A push of impulse J gives the robot Delta v = J / m and
  moves the instantaneous capture point xi = x + v / omega by Delta v / omega.
- **Ankle alone** (0 steps): the centre of pressure can go to the stance sole's edge, r from
  its centre along the push (half the sole's length for forward and backward pushes, half its
  width sideways), so the robot recovers while xi stays within r: Delta v_0 = omega r.
- **N steps:** each step lands at most l from the stance foot along the push, no sooner than
  dt after the push; while it swings, the CoP holds at the edge r. Then d_N = (d_(N-1) - r + l)
  exp(-omega dt) + r with d_0 = r, and Delta v_N = omega d_N; d_inf = r + l exp(-omega dt) /
  (1 - exp(-omega dt)). (l, dt) is the one step, of all the swing foot's IK-reachable targets
  at the gait's stance height inside the SDF's joint limits, that maximises d_1 = r + l
  exp(-omega dt); dt is the longest of that step's joint moves over the joint's SDF velocity
  limit, from the feet side by side.

Every assumption favours the controller, so these are upper bounds on what any controller of
this robot can recover from: a point-mass pendulum at fixed height; the CoM above the stance
sole's centre when the push comes; the CoP anywhere on the sole at once; no friction limit;
the swing starts with the push, needs no lift and lands exactly; the legs' own momentum and
the servo's torque limit are left out. Sideways means toward the swing leg: a push toward the
stance leg would need a cross-over step, so it has the ankle bound only.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys
from pathlib import Path

import numpy as np

from drake_ferl.cli import check_writable, describe, run_main, write_json
from drake_ferl.config import GaitConfig
from drake_ferl.config_io import load_config
from drake_ferl.kinematics import leg_ik
from drake_ferl.robot import RobotModel, load_robot

DIRECTIONS = {"forward": np.array([1.0, 0.0]), "backward": np.array([-1.0, 0.0]),
              "sideways": np.array([0.0, 1.0])}  # sideways: +y, toward the left swing leg
PUSH_SECONDS = 0.005  # the paper's push: one 5 ms physics step
MAX_STEPS = 3  # d_1 ... d_3 listed, then d_inf
GRID = 0.002  # m, the spacing of the swing foot's candidate targets


@dataclasses.dataclass(frozen=True)
class StepLimit:
    """The best single step along one direction."""

    length: float  # m, landing distance from the stance foot's centre along the push
    seconds: float  # the shortest swing the servos' velocity limits allow
    target: tuple[float, float, float]  # the swing ankle's target, trunk frame


@dataclasses.dataclass(frozen=True)
class PushBound:
    """The recoverable velocity change [m/s] along one direction, by number of steps."""

    direction: str
    sole_edge: float  # r, m
    step: StepLimit
    delta_v: dict[str, float]  # "0", "1", ..., "inf" -> m/s

    def impulse(self, mass: float) -> dict[str, float]:
        """The same as impulses [N s] on a robot of ``mass``."""
        return {k: v * mass for k, v in self.delta_v.items()}


def capture_distances(omega: float, edge: float, length: float, seconds: float,
                      steps: int = MAX_STEPS) -> dict[str, float]:
    """d_0 ... d_steps and d_inf [m] of the LIPM with a sole edge ``edge`` and steps of
    ``length`` every ``seconds`` (the module docstring)."""
    decay = math.exp(-omega * seconds)
    distances = {"0": edge}
    d = edge
    for n in range(1, steps + 1):
        d = (d - edge + length) * decay + edge
        distances[str(n)] = d
    distances["inf"] = edge + length * decay / (1.0 - decay) if decay < 1 else math.inf
    return distances


def standing_com_height(gait: GaitConfig, robot: RobotModel) -> float:
    """Height of Drake's CoM over the ground in the gait's first pose, soles flat on it."""
    from drake_ferl.gait import SinusoidalGait
    from drake_ferl.whole_body import whole_body_model

    model = whole_body_model(robot.sdf_path)
    q = SinusoidalGait(gait, robot).joint_reference(np.array([0.0]))[0]
    model.set_state(np.array([0.0, 0.0, gait.stance_height]), q)
    return float(model.com()[2])


def _feet(gait: GaitConfig, robot: RobotModel) -> tuple[np.ndarray, np.ndarray]:
    """The stance (right) and swing (left) ankle targets with the feet side by side."""
    z = -(gait.stance_height - robot.legs["left"].sole_drop)
    return (np.array([gait.stance_x, -gait.stance_width, z]),
            np.array([gait.stance_x, gait.stance_width, z]))


def best_step(direction: np.ndarray, omega: float, edge: float, gait: GaitConfig,
              robot: RobotModel) -> StepLimit:
    """The swing (left) foot's reachable target that maximises l exp(-omega dt)."""
    stance, start = _feet(gait, robot)
    leg, cols = robot.legs["left"], robot.leg_slice("left")
    lower, upper, speed = robot.lower[cols], robot.upper[cols], robot.velocity_limit[cols]
    q_start = leg_ik(start, leg)
    best, best_score = None, -math.inf
    for x in np.arange(-0.15, 0.15 + 1e-9, GRID):
        for y in np.arange(start[1] - 0.02, start[1] + 0.15 + 1e-9, GRID):
            target = np.array([x, y, start[2]])
            try:
                q = leg_ik(target, leg)
            except ValueError:
                continue
            if np.any(q < lower) or np.any(q > upper):
                continue
            length = float((target[:2] - stance[:2]) @ direction)
            seconds = float(np.max(np.abs(q - q_start) / speed))
            score = length * math.exp(-omega * seconds)
            if score > best_score:
                best, best_score = StepLimit(length, seconds, tuple(target.tolist())), score
    if best is None:
        raise ValueError("no reachable step target: the gait's stance is out of the leg's reach")
    return best


def push_bounds(gait: GaitConfig, robot: RobotModel | None = None) -> dict:
    """The bounds for ``gait`` (see the module docstring), as plain data."""
    robot = robot or load_robot()
    z = standing_com_height(gait, robot)
    g = robot.gravity
    omega = math.sqrt(g / z)
    length, width = robot.legs["left"].sole_size
    bounds = {}
    for name, direction in DIRECTIONS.items():
        edge = (length if direction[0] else width) / 2.0
        step = best_step(direction, omega, edge, gait, robot)
        distances = capture_distances(omega, edge, step.length, step.seconds)
        bounds[name] = PushBound(name, edge, step, {k: omega * d for k, d in distances.items()})
    mass = robot.total_mass
    return {
        "com_height_m": z, "omega_per_s": omega, "mass_kg": mass, "gravity": g,
        "push_seconds": PUSH_SECONDS,
        "bounds": {name: {**dataclasses.asdict(b), "impulse_Ns": b.impulse(mass),
                          "force_N_for_5ms": {k: v / PUSH_SECONDS
                                              for k, v in b.impulse(mass).items()}}
                   for name, b in bounds.items()},
    }


def table(result: dict) -> str:
    """The bounds as a Markdown table: Delta v [m/s], impulse [N s] and 5 ms force [N]."""
    keys = ["0", *(str(n) for n in range(1, MAX_STEPS + 1)), "inf"]
    head = ["push", "sole edge r", "best step l, dt",
            *(f"{'ankle' if k == '0' else k + (' step' if k == '1' else ' steps')}" for k in keys)]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for name, b in result["bounds"].items():
        step = b["step"]
        cells = [f"{b['delta_v'][k]:.3f} m/s = {b['impulse_Ns'][k]:.3f} N s "
                 f"({b['force_N_for_5ms'][k]:.0f} N)" for k in keys]
        lines.append(f"| {name} | {1e3 * b['sole_edge']:.1f} mm | {1e3 * step['length']:.0f} mm, "
                     f"{1e3 * step['seconds']:.0f} ms | " + " | ".join(cells) + " |")
    return "\n".join(lines)


PAPER_FORCES = (10.0, 300.0)  # N, the paper's push range (section III-C)


def plot_capture_jump(result: dict, path: Path) -> None:
    """Why 300 N is beyond this robot, as a figure: the capture point's jump Delta v / omega
    against the 5 ms push's force, beside the distances an ideal controller can take back with
    the ankle alone and with 1, 2, 3 and any number of steps (forward and sideways)."""
    from matplotlib.figure import Figure  # Agg canvas, no pyplot state

    from drake_ferl.figures import save_png

    omega, mass, seconds = result["omega_per_s"], result["mass_kg"], result["push_seconds"]
    force = np.linspace(0.0, 1.1 * PAPER_FORCES[1], 200)
    jump_mm = 1e3 * force * seconds / mass / omega
    fig = Figure(figsize=(7.5, 4.5), layout="constrained")
    ax = fig.subplots()
    ax.plot(force, jump_mm, color="k", lw=2, label="capture-point jump of the push")
    ax.axvspan(*PAPER_FORCES, color="0.9", label="the paper's pushes, 10-300 N")
    for name, color in (("forward", "C0"), ("sideways", "C1")):
        bound = result["bounds"][name]
        for k, style in (("0", ":"), ("1", "--"), ("inf", "-")):
            words = {"0": "ankle alone", "1": "one step", "inf": "any number of steps"}[k]
            d_mm = 1e3 * bound["delta_v"][k] / omega
            ax.axhline(d_mm, color=color, ls=style, lw=1.2,
                       label=f"{name}, {words}: {d_mm:.0f} mm = {bound['force_N_for_5ms'][k]:.0f} N")
    ax.set(xlabel="push force for 5 ms [N]", ylabel="capture point's jump [mm]",
           xlim=(0, force[-1]), ylim=(0, jump_mm[-1]),
           title=f"The largest recoverable push (LIPM, omega = {omega:.2f} 1/s, m = {mass:.2f} kg)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="upper left")
    save_png(fig, path)


def _main(args: argparse.Namespace) -> int:
    if args.json:
        check_writable(args.json)
    if args.plot:
        check_writable(args.plot)
    gait = load_config(GaitConfig, args.gait) if args.gait else GaitConfig()
    result = push_bounds(gait)
    result["gait_file"] = str(args.gait) if args.gait else None
    print(f"CoM height {result['com_height_m']:.4f} m, omega {result['omega_per_s']:.3f} 1/s, "
          f"mass {result['mass_kg']:.3f} kg; a 5 ms push of F newtons is F * 0.005 N s\n")
    print(table(result))
    if args.json:
        write_json(args.json, result)
        print(f"\nwrote {args.json}")
    if args.plot:
        plot_capture_jump(result, args.plot)
        print(f"wrote {args.plot}")
    return 0


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m drake_ferl.push_bounds",
                                description=describe(__doc__).split(": ", 1)[-1])
    p.add_argument("--gait", type=Path, metavar="FILE.yaml", help="the gait (default: the default)")
    p.add_argument("--json", type=Path, help="write the bounds as JSON")
    p.add_argument("--plot", type=Path, metavar="FILE.png",
                   help="draw the capture point's jump against the push force, with the bounds")
    return run_main(_main, p, argv)


if __name__ == "__main__":
    sys.exit(main())
