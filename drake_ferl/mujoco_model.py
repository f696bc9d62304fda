"""The KHR-3HV as a MuJoCo model (MJCF), generated from the plant that Drake parses.

Nothing here restates a robot fact: bodies, masses, centres of mass and inertias, joint frames,
axes and limits, the collision and visual geometry and the servos' PD gains and effort limit
are all read from the MultibodyPlant and SceneGraph that ``robot.add_robot`` builds from the
SDF, so ``khr3hv.sdf`` stays the one source.

How Drake's quantities map to MuJoCo's:
- a revolute joint (frames F on the parent, M on the child, X_FM(0) = I) becomes a child body
  at X_PC = X_PF X_CM^-1 in its parent with a hinge at p_CM about R_CM axis, so both engines
  have the same pose for the same joint angles;
- inertia: mass, centre of mass and the full inertia tensor about it (``fullinertia``);
- the servo (Drake's joint-actuator PD, u = clamp(kp (q_d - q) + kd (v_d - v), +-effort)):
  a ``general`` actuator with gain kp and bias (0, -kp, -kd), clamped by ``forcerange``; its
  control is q_d + (kd / kp) v_d (``servo_control``), which gives the same torque;
- contact: one explicit ``pair`` of each collision geometry with the ground, with the
  friction that Drake combines from the two geometries' (2 mu1 mu2 / (mu1 + mu2)), as
  MuJoCo's own rule (the larger) would differ. MuJoCo's soft-contact parameters (solref,
  solimp) stay at its defaults: Drake's point-contact stiffness and Hunt-Crossley
  dissipation have no exact MuJoCo counterpart, which is one of the differences a sim-to-sim
  test measures.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np

GROUND = "ground"
# MuJoCo steps per Drake plant step (5 ms): 0.05 ms, the step at which MuJoCo's verdict on the
# fast walkers stops moving (analysis/sim2sim/step_convergence/); sim2sim's default.
DEFAULT_SUBSTEPS = 100


@dataclasses.dataclass(frozen=True)
class ServoGains:
    kp: float
    kd: float
    effort: float


def _num(values) -> str:
    return " ".join(repr(float(v)) for v in np.atleast_1d(values))


def _pose_attrs(X) -> str:
    q = X.rotation().ToQuaternion()
    return f'pos="{_num(X.translation())}" quat="{_num([q.w(), q.x(), q.y(), q.z()])}"'


def _combined_friction(mu_a: float, mu_b: float) -> float:
    """Drake's combination of two geometries' friction coefficients."""
    return 0.0 if mu_a + mu_b == 0 else 2 * mu_a * mu_b / (mu_a + mu_b)


def _shape_attrs(shape) -> str | None:
    from pydrake.geometry import Box, Cylinder, Sphere

    if isinstance(shape, Sphere):
        return f'type="sphere" size="{_num(shape.radius())}"'
    if isinstance(shape, Box):
        return f'type="box" size="{_num(np.array([shape.width(), shape.depth(), shape.height()]) / 2)}"'
    if isinstance(shape, Cylinder):
        return f'type="cylinder" size="{_num([shape.radius(), shape.length() / 2])}"'
    return None


def build_plant(sdf_path: Path, time_step: float):
    """The robot alone in a plant (no ground), finalised, with its SceneGraph."""
    from pydrake.geometry import SceneGraph
    from pydrake.multibody.plant import MultibodyPlant

    from drake_ferl.robot import add_robot

    plant = MultibodyPlant(time_step=time_step)
    scene_graph = SceneGraph()
    plant.RegisterAsSourceForSceneGraph(scene_graph)
    model = add_robot(plant, sdf_path)
    plant.Finalize()
    return plant, scene_graph, model


def stable_armature(kp: float, time_step: float) -> float:
    """The smallest joint armature [kg m^2] at which a PD servo of stiffness ``kp`` stays
    stable over one ``time_step`` in MuJoCo: omega h < 2 with omega = sqrt(kp / I).

    MuJoCo's implicit integrators treat damping implicitly but stiffness explicitly, and the
    KHR-3HV's distal links are light (the foot about 1e-5 kg m^2 about its roll axis), so
    without it the servo (20 N m/rad) oscillates at 5 ms and the robot hops on the spot.
    Drake's SAP integrates the PD implicitly in position as well and needs none. The armature
    stands in for the servo's reflected rotor inertia, which the SDF does not model (the
    maker gives no gear ratio), and is a difference between the two engines' models."""
    return kp * time_step ** 2 / 4.0


def mjcf(sdf_path: str | Path | None = None, *, time_step: float | None = None,
         ground_friction: float | None = None, armature: float | None = None) -> str:
    """The MJCF text of the robot on a flat ground plane (z = 0).

    ``time_step`` defaults to SimConfig's plant step; ``ground_friction`` to the dynamic
    friction of the ground SDF that the Drake scenes use; ``armature`` (per joint) to
    ``stable_armature`` of the stiffest servo at that step."""
    from pydrake.geometry import Role
    from pydrake.multibody.tree import RevoluteJoint

    from drake_ferl.config import SimConfig
    from drake_ferl.robot import TRUNK_BODY

    sim = SimConfig()
    sdf_path = Path(sdf_path) if sdf_path is not None else sim.sdf_path
    time_step = sim.time_step if time_step is None else time_step
    if ground_friction is None:
        ground_friction = ground_sdf_friction()
    plant, scene_graph, model = build_plant(sdf_path, time_step)
    inspector = scene_graph.model_inspector()
    children: dict[int, list] = {}
    joint_of: dict[int, RevoluteJoint] = {}
    for index in plant.GetJointIndices(model):
        joint = plant.get_joint(index)
        if joint.parent_body().index() == plant.world_body().index():
            continue  # the floating base Drake adds at Finalize: MuJoCo's freejoint
        if not isinstance(joint, RevoluteJoint):
            raise NotImplementedError(f"joint {joint.name()} is a {type(joint).__name__}: only "
                                      "revolute joints are exported")
        children.setdefault(int(joint.parent_body().index()), []).append(joint.child_body())
        joint_of[int(joint.child_body().index())] = joint
    gains = servo_gains(plant, model)
    if armature is None:
        armature = stable_armature(max(g.kp for g in gains.values()), time_step)
    pairs: list[str] = []

    def geoms(body, indent: str) -> list[str]:
        frame = plant.GetBodyFrameIdOrThrow(body.index())
        lines = []
        for gid in inspector.GetGeometries(frame, Role.kProximity):
            attrs = _shape_attrs(inspector.GetShape(gid))
            if attrs is None:
                continue
            name = f"{body.name()}_{inspector.GetName(gid).split('::')[-1]}"
            friction = inspector.GetProximityProperties(gid).GetProperty(
                "material", "coulomb_friction").dynamic_friction()
            lines.append(f'{indent}<geom name="{name}" {attrs} '
                         f'{_pose_attrs(inspector.GetPoseInFrame(gid))} contype="0" '
                         f'conaffinity="0" group="3" rgba="0.9 0.4 0.2 0.5"/>')
            mu = _combined_friction(friction, ground_friction)
            pairs.append(f'    <pair geom1="{name}" geom2="{GROUND}" condim="3" '
                         f'friction="{_num([mu, mu, 0.005, 0.0001, 0.0001])}"/>')
        for gid in inspector.GetGeometries(frame, Role.kIllustration):
            attrs = _shape_attrs(inspector.GetShape(gid))
            if attrs is None:
                continue
            props = inspector.GetIllustrationProperties(gid)
            color = "0.6 0.6 0.6 1"
            if props.HasProperty("phong", "diffuse"):
                rgba = props.GetProperty("phong", "diffuse")
                color = _num([rgba.r(), rgba.g(), rgba.b(), rgba.a()])
            lines.append(f'{indent}<geom {attrs} {_pose_attrs(inspector.GetPoseInFrame(gid))} '
                         f'contype="0" conaffinity="0" group="1" mass="0" rgba="{color}"/>')
        return lines

    def inertial(body, indent: str) -> str:
        M = body.default_spatial_inertia()
        com = M.get_com()
        inertia = M.Shift(com).CalcRotationalInertia().CopyToFullMatrix3()
        full = [inertia[0, 0], inertia[1, 1], inertia[2, 2], inertia[0, 1], inertia[0, 2],
                inertia[1, 2]]
        return (f'{indent}<inertial pos="{_num(com)}" mass="{_num(M.get_mass())}" '
                f'fullinertia="{_num(full)}"/>')

    def body_xml(body, indent: str) -> list[str]:
        joint = joint_of.get(int(body.index()))
        lines = []
        if joint is None:  # the floating trunk
            lines.append(f'{indent}<body name={quoteattr(body.name())} pos="0 0 0">')
            lines.append(f'{indent}  <freejoint name={quoteattr(body.name())}/>')
        else:
            X_PF = joint.frame_on_parent().GetFixedPoseInBodyFrame()
            X_CM = joint.frame_on_child().GetFixedPoseInBodyFrame()
            X_PC = X_PF.multiply(X_CM.inverse())
            axis = X_CM.rotation().multiply(joint.revolute_axis())
            lines.append(f'{indent}<body name={quoteattr(body.name())} {_pose_attrs(X_PC)}>')
            lines.append(f'{indent}  <joint name={quoteattr(joint.name())} type="hinge" '
                         f'pos="{_num(X_CM.translation())}" axis="{_num(axis)}" '
                         f'range="{_num([joint.position_lower_limit(), joint.position_upper_limit()])}" '
                         f'limited="true" armature="{_num(armature)}"/>')
        lines.append(inertial(body, indent + "  "))
        lines += geoms(body, indent + "  ")
        for child in children.get(int(body.index()), []):
            lines += body_xml(child, indent + "  ")
        lines.append(f"{indent}</body>")
        return lines

    trunk = plant.GetBodyByName(TRUNK_BODY, model)
    bodies = body_xml(trunk, "    ")
    actuators = [f'    <general name={quoteattr(name)} joint={quoteattr(name)} '
                 f'gainprm="{_num(g.kp)}" biastype="affine" biasprm="{_num([0.0, -g.kp, -g.kd])}" '
                 f'forcerange="{_num([-g.effort, g.effort])}" forcelimited="true"/>'
                 for name, g in gains.items()]
    return "\n".join([
        '<mujoco model="khr3hv">',
        f"  <!-- generated by drake_ferl.mujoco_model from {sdf_path.name}; do not edit -->",
        '  <compiler angle="radian" autolimits="true"/>',
        f'  <option timestep="{_num(time_step)}" gravity="{_num(plant.gravity_field().gravity_vector())}" '
        'integrator="implicitfast"/>',
        "  <worldbody>",
        f'    <geom name="{GROUND}" type="plane" size="20 20 0.1" rgba="0.75 0.78 0.72 1" '
        'contype="0" conaffinity="0"/>',
        '    <light pos="0 -1 2" dir="0 0.5 -1"/>',
        *bodies,
        "  </worldbody>",
        "  <contact>", *pairs, "  </contact>",
        "  <actuator>", *actuators, "  </actuator>",
        "</mujoco>", ""])


def servo_gains(plant, model) -> dict[str, ServoGains]:
    """Each actuated joint's PD gains and effort limit, in the plant's actuator order."""
    out = {}
    for index in plant.GetJointActuatorIndices(model):
        actuator = plant.get_joint_actuator(index)
        gains = actuator.get_controller_gains()
        out[actuator.joint().name()] = ServoGains(float(gains.p), float(gains.d),
                                                  float(actuator.effort_limit()))
    return out


def servo_control(q_desired: np.ndarray, v_desired: np.ndarray,
                  gains: list[ServoGains]) -> np.ndarray:
    """The MuJoCo control of each servo actuator that gives Drake's PD torque."""
    kp = np.array([g.kp for g in gains])
    kd = np.array([g.kd for g in gains])
    return np.asarray(q_desired) + kd / kp * np.asarray(v_desired)


def ground_sdf_friction() -> float:
    """The dynamic friction coefficient of the flat ground that the Drake scenes load."""
    from pydrake.geometry import Role, SceneGraph
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import MultibodyPlant

    from drake_ferl.config import GROUND_SDF

    plant = MultibodyPlant(time_step=0.0)
    scene_graph = SceneGraph()
    plant.RegisterAsSourceForSceneGraph(scene_graph)
    Parser(plant).AddModels(str(GROUND_SDF))
    plant.Finalize()
    inspector = scene_graph.model_inspector()
    (gid,) = inspector.GetAllGeometryIds(Role.kProximity)
    return float(inspector.GetProximityProperties(gid).GetProperty(
        "material", "coulomb_friction").dynamic_friction())


def main(argv: list[str] | None = None) -> int:
    """``python -m drake_ferl.mujoco_model --out FILE.xml``: write the MJCF (to view it:
    ``python -m mujoco.viewer --mjcf FILE.xml``)."""
    import argparse

    from drake_ferl.cli import UsageError, check_writable, run_main
    from drake_ferl.config import SimConfig
    from drake_ferl.config_io import atomic_write_text

    converged = SimConfig().time_step / DEFAULT_SUBSTEPS  # sim2sim's MuJoCo step
    p = argparse.ArgumentParser(prog="python -m drake_ferl.mujoco_model",
                                description="write the KHR-3HV's MJCF, generated from its SDF")
    p.add_argument("--out", type=Path, required=True, metavar="FILE.xml")
    p.add_argument("--sdf", type=Path, help="the robot SDF (default: the package's khr3hv.sdf)")
    p.add_argument("--time-step", type=float, default=converged, metavar="S",
                   help=f"MuJoCo's step [s] (default {converged:g}, sim2sim's: at 1 ms and "
                        "coarser the fast gaits fall in MuJoCo, analysis/sim2sim/step_convergence/)")

    def body(args: argparse.Namespace) -> int:
        if not args.time_step > 0:
            raise UsageError(f"--time-step must be > 0 s, got {args.time_step}")
        check_writable(args.out)
        atomic_write_text(args.out, mjcf(args.sdf, time_step=args.time_step))
        print(f"wrote {args.out} (MuJoCo step {args.time_step:g} s)")
        return 0

    return run_main(body, p, argv)


if __name__ == "__main__":
    import sys

    sys.exit(main())
