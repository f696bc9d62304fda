"""What the feet do at the risers: an instrumented rollout of a FERL diagram on the stairs.

Issue 19 asks why the reference alone falls at the first risers. This module simulates one
episode plant step by plant step (5 ms; the reference and the action still update at the
control rate, so the motion is the one ``evaluate`` sees) and records, per foot:

- each touchdown: the sole's fore-aft extent (the contact spheres' outline) against the riser
  edges, which tread it lands on and whether it straddles an edge;
- each swing: the sole's lowest point over every riser edge it crosses (its clearance) and
  whether a sphere touched a riser's vertical face (a stub);
- the trunk: x against the stairs plan's ``trunk_x(t)``, height, roll and pitch, and the fall.

The geometry of the flight (edges, treads) is pure numpy and tested on its own; the rollout
reads Drake's contact results, so a "stub" is what the simulated contact did.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from drake_ferl.config import Scenario, StairsConfig
from drake_ferl.robot import SIDES
from drake_ferl.terrain import riser_edges, tread_of

STUB_NORMAL = 0.5  # |n_x| of a contact normal above this: the sphere touches a riser face
CONTACT_FORCE = 0.2  # N, a foot with more normal force than this is on the ground
AIR_STEPS = 4  # plant steps (20 ms) without contact before a new contact counts as touchdown


@dataclasses.dataclass(frozen=True)
class Foothold:
    """Where a sole landed, relative to the flight."""

    heel_x: float  # m, world x of the sole's rear outline
    toe_x: float  # m, and of its front outline
    heel_tread: int  # tread under the heel
    toe_tread: int  # tread under the toe
    to_next_riser: float  # m, from the toe to the next riser ahead (negative: past it)
    from_last_edge: float  # m, from the edge behind the heel to the heel (negative: behind)

    @property
    def straddles(self) -> bool:
        """Heel and toe on different treads: the sole bridges an edge."""
        return self.heel_tread != self.toe_tread


def foothold(heel_x: float, toe_x: float, stairs: StairsConfig) -> Foothold:
    """Classify a sole spanning [heel_x, toe_x] against the risers of ``stairs``."""
    if toe_x < heel_x:
        raise ValueError(f"toe_x ({toe_x}) must be >= heel_x ({heel_x})")
    edges = riser_edges(stairs)
    heel_tread = int(tread_of(heel_x, stairs))
    toe_tread = int(tread_of(toe_x, stairs))
    ahead = edges[edges > toe_x]
    behind = edges[edges <= heel_x]
    return Foothold(float(heel_x), float(toe_x), heel_tread, toe_tread,
                    float(ahead[0] - toe_x) if len(ahead) else math.inf,
                    float(heel_x - behind[-1]) if len(behind) else math.inf)


def edge_clearance(x_lo: np.ndarray, x_hi: np.ndarray, z_low: np.ndarray,
                   stairs: StairsConfig) -> dict[int, float]:
    """Per riser k (0-based) crossed: the lowest sole height above that riser's top while the
    sole's fore-aft extent [x_lo, x_hi] overlaps its edge (samples of one swing)."""
    edges = riser_edges(stairs)
    out: dict[int, float] = {}
    for k, edge in enumerate(edges):
        over = (x_lo <= edge) & (x_hi >= edge)
        if over.any():
            out[k] = float(np.min(z_low[over]) - (k + 1) * stairs.rise)
    return out


@dataclasses.dataclass
class _FootLog:
    """The running account of one foot."""

    air_steps: int = 0
    touchdowns: list = dataclasses.field(default_factory=list)
    swings: list = dataclasses.field(default_factory=list)
    swing_lo: list = dataclasses.field(default_factory=list)
    swing_hi: list = dataclasses.field(default_factory=list)
    swing_z: list = dataclasses.field(default_factory=list)
    swing_stub: bool = False
    swing_start: float = 0.0


def probe_episode(scenario: Scenario, seed: int, seconds: float = 25.0) -> dict:
    """Simulate the reference alone (w = 0 as given in ``scenario``) on its stairs for one
    episode from ``seed`` (the initial-state noise drawn as ``evaluate`` draws it) and
    return the per-touchdown, per-swing and trunk records (JSON-ready)."""
    from drake_ferl.diagram import build_closed_loop
    from drake_ferl.rollout import Rollout, is_fallen, trunk_state
    from drake_ferl.stairs_plan import StairsPlan

    stairs = scenario.sim.stairs
    ferl = build_closed_loop(scenario, None, include_pusher=False)
    plant = ferl.plant
    rollout = Rollout(ferl)
    rollout.reset(np.random.default_rng(seed))
    context = rollout.context
    plant_context = plant.GetMyContextFromRoot(context)
    inspector = ferl.scene_graph.model_inspector()
    feet, spheres = {}, {}
    for side in SIDES:
        body = plant.GetBodyByName(f"{side}_foot", ferl.model)
        feet[side] = body
        pts = []
        for gid in plant.GetCollisionGeometriesForBody(body):
            pts.append((inspector.GetPoseInFrame(gid).translation(),
                        inspector.GetShape(gid).radius()))
        spheres[side] = pts
    foot_of = {feet[s].index(): s for s in SIDES}
    plan_cfg = scenario.control.stairs_plan
    plan = (StairsPlan.from_config(scenario.gait, scenario.sim, plan_cfg) if plan_cfg.enabled
            else StairsPlan(scenario.gait, scenario.sim))

    def plan_x(t: float) -> float:  # the plan's trunk, with the footholds' shift
        return float(plan.trunk_x(t) + (plan.trunk_shift(t)[0] if plan.footholds else 0.0))

    dt = scenario.sim.time_step
    logs = {s: _FootLog() for s in SIDES}
    trunk_rows = []
    fall = None
    steps = int(round(seconds / dt))
    for k in range(1, steps + 1):
        t = k * dt
        try:
            rollout.simulator.AdvanceTo(t)
        except RuntimeError as error:
            fall = {"time": t, "simulator_error": str(error).splitlines()[0]}
            break
        contacts = plant.get_contact_results_output_port().Eval(plant_context)
        force = {s: 0.0 for s in SIDES}
        stub = {s: False for s in SIDES}
        for i in range(contacts.num_point_pair_contacts()):
            info = contacts.point_pair_contact_info(i)
            for body_index in (info.bodyA_index(), info.bodyB_index()):
                side = foot_of.get(body_index)
                if side is None:
                    continue
                f = info.contact_force()
                force[side] += abs(float(f[2]))
                n = info.point_pair().nhat_BA_W
                if abs(float(n[0])) > STUB_NORMAL:
                    stub[side] = True
        state = trunk_state(ferl, context)
        for side in SIDES:
            pose = plant.EvalBodyPoseInWorld(plant_context, feet[side])
            centers = np.array([pose.multiply(p) for p, _ in spheres[side]])
            r = max(rad for _, rad in spheres[side])
            lo, hi = float(centers[:, 0].min() - r), float(centers[:, 0].max() + r)
            z_low = float(centers[:, 2].min() - r)
            log = logs[side]
            on = force[side] > CONTACT_FORCE
            if on and log.air_steps >= AIR_STEPS:
                hold = foothold(lo, hi, stairs)
                clear = edge_clearance(np.array(log.swing_lo), np.array(log.swing_hi),
                                       np.array(log.swing_z), stairs)
                log.swings.append({"start": log.swing_start, "end": t,
                                   "edge_clearance_mm": {str(e): 1e3 * c
                                                         for e, c in clear.items()},
                                   "stubbed_riser": bool(log.swing_stub or stub[side])})
                log.touchdowns.append({
                    "time": t, **dataclasses.asdict(hold), "straddles": hold.straddles,
                    "stub_at_touchdown": bool(stub[side]),
                    "trunk_x": float(state.position[0]),
                    "plan_trunk_x": plan_x(t),
                    "plan_tread": int(round(float(plan.foothold_height(t)) / stairs.rise))
                    if plan_cfg.enabled else None})
            if on:
                if log.air_steps > 0 and stub[side]:
                    log.swing_stub = True
                log.air_steps = 0
                log.swing_lo, log.swing_hi, log.swing_z = [], [], []
                log.swing_stub = False
            else:
                if log.air_steps == 0:
                    log.swing_start = t
                log.air_steps += 1
                log.swing_lo.append(lo)
                log.swing_hi.append(hi)
                log.swing_z.append(z_low)
            if stub[side]:
                log.swing_stub = True  # a riser touch while (or as) this foot moves
        roll, pitch, _ = state.roll_pitch_yaw
        if k % int(round(scenario.sim.control_period / dt)) == 0:
            trunk_rows.append([t, *state.position, roll, pitch, plan_x(t)])
        if is_fallen(ferl, state):
            fall = {"time": t, "x": float(state.position[0]), "z": float(state.position[2]),
                    "roll_deg": math.degrees(roll), "pitch_deg": math.degrees(pitch),
                    "plan_trunk_x": plan_x(t)}
            break
    trunk = np.array(trunk_rows)
    return {"seed": seed, "fall": fall,
            "feet": {s: {"touchdowns": logs[s].touchdowns, "swings": logs[s].swings}
                     for s in SIDES},
            "trunk": {"time": trunk[:, 0].tolist(), "x": trunk[:, 1].tolist(),
                      "z": trunk[:, 3].tolist(), "roll": trunk[:, 4].tolist(),
                      "pitch": trunk[:, 5].tolist(), "plan_x": trunk[:, 6].tolist()}}
