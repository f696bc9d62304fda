"""The one builder of every FERL diagram variant, and ``python -m drake_ferl.diagram``.

Variants (``action_source``):
- ``"port"``: training. The action is an exported input port ``action``, sampled by a
  ZeroOrderHold at the control rate; the Gymnasium env fixes it each step.
- ``"policy"``: closed loop. A PolicySystem maps the observation to the action.
- ``"zero"``: the action is zero: with ``control.weight = 0`` (or any weight) the robot plays
  its reference alone.
Plain RL (``control.reference = False``) drops the reference system; the adder then commands
q_cmd = clip(q_zero + S * a).

Timing: the reference, the action hold and the policy all update at t_k = k * control_period,
together with the plant's own step. The plant step that starts at t_k still sees the values
of t_(k-1), so every variant has the same one-plant-step command latency.
"""

from __future__ import annotations

import argparse
import dataclasses
import functools
import shutil
import sys
from pathlib import Path

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, ZeroOrderHold

from drake_ferl.capture_step import CaptureStepper, PeriodicVelocity
from drake_ferl.config import ControlConfig, GaitConfig, Scenario, SimConfig
from drake_ferl.config_io import ConfigError, atomic_write_text, with_overrides
from drake_ferl.gait import SinusoidalGait
from drake_ferl.kinematics import leg_fk
from drake_ferl.robot import SIDES, TRUNK_BODY, RobotModel, add_robot, load_robot
from drake_ferl.systems.adder import WeightedAdder
from drake_ferl.systems.capture_reference import CaptureStepReference
from drake_ferl.systems.observer import ObservationSystem
from drake_ferl.systems.policy import PolicyFn, PolicySystem
from drake_ferl.systems.pusher import Pusher
from drake_ferl.systems.reference import ReferenceGaitSystem
from drake_ferl.systems.servo_limit import TorqueSpeedServo
from drake_ferl.terrain import add_terrain, ground_height

ACTION_SOURCES = ("port", "policy", "zero")


@dataclasses.dataclass
class FerlDiagram:
    """A built diagram and handles to its parts."""

    scenario: Scenario
    diagram: object
    plant: object
    scene_graph: object
    model: object
    robot: RobotModel
    gait: SinusoidalGait
    adder: WeightedAdder
    observer: ObservationSystem
    pusher: Pusher | None
    reference: ReferenceGaitSystem | CaptureStepReference | None = None
    policy: PolicySystem | None = None
    action_port: object | None = None  # exported input port (action_source == "port")
    observation_port: object | None = None  # exported output port
    visualizer: object | None = None  # MeshcatVisualizer, when built with meshcat

    def trunk(self):
        return self.plant.GetBodyByName(TRUNK_BODY, self.model)

    @functools.cached_property
    def trunk_state_slices(self) -> tuple[slice, slice]:
        """Where the trunk's floating-base [quaternion wxyz, position] (7) and [angular,
        translational velocity] (6) sit in the plant's state vector [q; v]."""
        return floating_state_slices(self.plant, self.trunk())


def floating_state_slices(plant, body) -> tuple[slice, slice]:
    """Where a floating ``body``'s [quaternion wxyz, position] (7) and [angular, translational
    velocity] (6) sit in ``plant``'s state vector [q; v]."""
    q_start = body.floating_positions_start()
    v_start = plant.num_positions() + body.floating_velocities_start_in_v()
    return slice(q_start, q_start + 7), slice(v_start, v_start + 6)


def build_diagram(scenario: Scenario, *, action_source: str = "port",
                  policy: PolicyFn | None = None, include_phase: bool = False,
                  include_pusher: bool = True, meshcat=None) -> FerlDiagram:
    """Build the KHR-3HV FERL diagram described by ``scenario``.

    ``policy`` is required for ``action_source="policy"``. ``include_phase`` adds the gait
    phase [sin, cos] to the observation. ``include_pusher=False`` leaves out the Pusher, whose
    Python output the plant evaluates at every step. ``meshcat`` adds a MeshcatVisualizer.
    """
    if action_source not in ACTION_SOURCES:
        raise ConfigError(f"action_source must be one of {ACTION_SOURCES}, got {action_source!r}")
    if (action_source == "policy") != (policy is not None):
        raise ConfigError("a policy must be given exactly when action_source='policy'")
    sim, control = scenario.sim, scenario.control
    if include_phase and not control.reference:
        raise ConfigError("the phase observation needs the reference gait (control.reference)")
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlant(
        MultibodyPlantConfig(time_step=sim.time_step,
                             discrete_contact_approximation=sim.contact_approximation),
        builder)
    plant.set_name("plant")
    model = add_robot(plant, sim.sdf_path)
    add_terrain(plant, sim, scene_graph, plant.GetBodyByName(TRUNK_BODY, model))
    plant.Finalize()
    if not plant.GetBodyByName(TRUNK_BODY, model).is_floating_base_body():
        # rollout.trunk_state reads the trunk's pose and velocity from its floating-base state.
        raise ConfigError(f"the SDF's {TRUNK_BODY!r} link must be the robot's floating base")
    robot = load_robot(sim.sdf_path)
    actuated = [plant.get_joint_actuator(i).joint().name() for i in plant.GetJointActuatorIndices()]
    if tuple(actuated) != robot.joint_names:
        raise ConfigError(f"actuator order {actuated} differs from the joint order "
                          f"{robot.joint_names}")
    plan = None
    if control.stairs_plan.enabled:
        from drake_ferl.stairs_plan import StairsPlan

        plan = StairsPlan.from_config(scenario.gait, sim, control.stairs_plan)
    gait = SinusoidalGait(scenario.gait, robot, heights=plan)

    adder = builder.AddNamedSystem("weighted_adder", WeightedAdder(
        span=robot.span(control.span_fraction), lower=robot.lower, upper=robot.upper,
        weight=control.weight, reference=control.reference))
    if sim.servo_torque_speed:
        servo = builder.AddNamedSystem("torque_speed_servo",
                                       TorqueSpeedServo(plant, model, robot.joint_names))
        builder.Connect(adder.desired_state_port, servo.desired_state_port)
        builder.Connect(plant.get_state_output_port(), servo.plant_state_port)
        builder.Connect(servo.limited_desired_state_port,
                        plant.get_desired_state_input_port(model))
    else:
        builder.Connect(adder.desired_state_port, plant.get_desired_state_input_port(model))

    reference = None
    if control.reference:
        reference = builder.AddNamedSystem("reference_gait", _reference_system(
            scenario, gait, robot, plant, model))
        builder.Connect(reference.q_ref_port, adder.q_ref_port)
        builder.Connect(reference.v_ref_port, adder.v_ref_port)
        if control.capture_step.enabled:
            builder.Connect(plant.get_state_output_port(), reference.plant_state_port)

    observer = builder.AddNamedSystem("observer", ObservationSystem(
        plant, model, robot.joint_names, include_phase=include_phase))
    builder.Connect(plant.get_state_output_port(), observer.plant_state_port)
    if include_phase:
        builder.Connect(reference.phase_port, observer.phase_port)

    pusher = None
    if include_pusher:
        trunk = plant.GetBodyByName(TRUNK_BODY, model)
        pusher = builder.AddNamedSystem("pusher", Pusher(trunk.index(), trunk.default_com()))
        builder.Connect(pusher.spatial_forces_port, plant.get_applied_spatial_force_input_port())

    n = robot.num_joints
    policy_system = None
    action_port = None
    if action_source == "port":
        hold = builder.AddNamedSystem("action_hold", ZeroOrderHold(sim.control_period, n))
        builder.Connect(hold.get_output_port(), adder.action_port)
        action_port = builder.ExportInput(hold.get_input_port(), "action")
    elif action_source == "policy":
        policy_system = builder.AddNamedSystem("policy", PolicySystem(
            policy, observer.size, n, sim.control_period))
        builder.Connect(observer.observation_port, policy_system.observation_port)
        builder.Connect(policy_system.action_port, adder.action_port)
    else:
        zero = builder.AddNamedSystem("zero_action", ConstantVectorSource(np.zeros(n)))
        builder.Connect(zero.get_output_port(), adder.action_port)
    observation_port = builder.ExportOutput(observer.observation_port, "observation")

    visualizer = None
    if meshcat is not None:
        from pydrake.geometry import MeshcatVisualizer, MeshcatVisualizerParams

        from drake_ferl.systems.camera import TrunkCamera

        params = MeshcatVisualizerParams(publish_period=1 / 30)
        visualizer = MeshcatVisualizer.AddToBuilder(builder, scene_graph, meshcat, params)
        camera = builder.AddNamedSystem("trunk_camera", TrunkCamera(
            meshcat, plant.GetBodyByName(TRUNK_BODY, model).index(), params.publish_period))
        builder.Connect(plant.get_body_poses_output_port(), camera.body_poses_port)
    diagram = builder.Build()
    diagram.set_name("khr3hv_ferl")
    return FerlDiagram(
        scenario=scenario, diagram=diagram, plant=plant, scene_graph=scene_graph, model=model,
        robot=robot, gait=gait, adder=adder, observer=observer, pusher=pusher,
        reference=reference, policy=policy_system,
        action_port=diagram.get_input_port(action_port) if action_port is not None else None,
        observation_port=diagram.get_output_port(observation_port), visualizer=visualizer)


def _reference_system(scenario: Scenario, gait: SinusoidalGait, robot: RobotModel, plant,
                      model) -> ReferenceGaitSystem | CaptureStepReference:
    """The paper's time-based reference, or the capture-step variant when it is enabled."""
    capture = scenario.control.capture_step
    period = scenario.sim.control_period
    if not capture.enabled:
        return ReferenceGaitSystem(gait, period)
    from drake_ferl.push_bounds import standing_com_height

    omega = float(np.sqrt(robot.gravity / standing_com_height(scenario.gait, robot)))
    trunk_q, trunk_v = floating_state_slices(plant, plant.GetBodyByName(TRUNK_BODY, model))
    if capture.nominal_velocity == "plan":
        from drake_ferl.capture_step import planned_trunk_velocity

        nominal = planned_trunk_velocity(gait)
    else:
        nominal = undisturbed_trunk_velocity(scenario.gait, scenario.sim)
    return CaptureStepReference(CaptureStepper(gait, capture, omega, nominal), period,
                                plant.num_positions() + plant.num_velocities(), trunk_q, trunk_v)


@functools.lru_cache(maxsize=8)
def undisturbed_trunk_velocity(gait: GaitConfig, sim: SimConfig, cycles: int = 6
                               ) -> PeriodicVelocity:
    """The trunk's horizontal velocity (heading frame) over the cycle of the reference gait
    walking alone on flat ground from rest without noise, fitted over ``cycles`` cycles after
    its ramp and the cycle that follows: the capture-step reference's zero error."""
    from pydrake.systems.analysis import Simulator

    from drake_ferl.capture_step import fit_periodic_velocity, to_heading_frame
    from drake_ferl.orientation import heading_yaw

    scenario = Scenario(gait=gait, sim=with_overrides(sim, terrain="flat"),
                        control=ControlConfig(weight=0.0), initial_joint_noise=0.0)
    ferl = build_closed_loop(scenario, None, include_pusher=False)
    simulator = Simulator(ferl.diagram)
    context = simulator.get_mutable_context()
    set_initial_state(ferl, context)
    simulator.Initialize()
    plant_context = ferl.plant.GetMyContextFromRoot(context)
    q_slice, v_slice = ferl.trunk_state_slices
    start = ferl.gait.periodic_from() + gait.period
    times = start + np.arange(int(round(cycles * gait.period / sim.control_period))) * sim.control_period
    velocities = []
    for t in times:
        simulator.AdvanceTo(t)
        state = ferl.plant.GetPositionsAndVelocities(plant_context)
        if state[q_slice][6] < scenario.fall.min_height:
            raise ConfigError(f"control.capture_step needs a gait that walks alone: this "
                              f"one falls at t = {t:.2f} s on flat ground (or "
                              f"control.capture_step.nominal_velocity: plan)")
        velocities.append(to_heading_frame(state[v_slice][3:5], heading_yaw(state[q_slice][:4])))
    return fit_periodic_velocity(times, np.array(velocities), ferl.gait)


def build_closed_loop(scenario: Scenario, policy: PolicyFn | None, *,
                      include_phase: bool = False, include_pusher: bool = True,
                      meshcat=None) -> FerlDiagram:
    """The closed-loop diagram of a policy, or of the reference alone (zero actions) when
    ``policy`` is None: the one place where that choice is made (evaluate, play,
    gait_quality, push_ceiling and montecarlo all build through it)."""
    return build_diagram(scenario, action_source="zero" if policy is None else "policy",
                         policy=policy, include_phase=include_phase,
                         include_pusher=include_pusher, meshcat=meshcat)


def initial_joint_positions(ferl: FerlDiagram) -> np.ndarray:
    """Joint angles at t = 0: the reference's first pose (plain RL: the same crouch)."""
    return ferl.gait.joint_reference(0.0)


def initial_trunk_pose(ferl: FerlDiagram, q_joints: np.ndarray, x: float = 0.0) -> RigidTransform:
    """A level trunk at world x with the lower sole resting on the ground below it."""
    robot = ferl.robot
    lowest = np.inf
    for side in SIDES:
        leg = robot.legs[side]
        p_T_ankle, R_T_foot = leg_fk(q_joints[robot.leg_slice(side)], leg)
        # Lowest contact point of the sole rectangle, with the foot's actual orientation.
        hx, hy = 0.5 * leg.sole_size[0], 0.5 * leg.sole_size[1]
        for dx in (-hx, hx):
            for dy in (-hy, hy):
                corner = leg.p_F_sole_center + np.array([dx, dy, 0.0])
                lowest = min(lowest, (p_T_ankle + R_T_foot @ corner)[2])
    z = float(ground_height(x, ferl.scenario.sim)) - lowest
    return RigidTransform(RotationMatrix(), [x, 0.0, z])


def set_initial_state(ferl: FerlDiagram, root_context, rng: np.random.Generator | None = None
                      ) -> None:
    """Pose the robot at rest in the gait's first posture (plus optional joint noise)."""
    plant_context = ferl.plant.GetMyMutableContextFromRoot(root_context)
    q = initial_joint_positions(ferl)
    noise = ferl.scenario.initial_joint_noise
    if noise > 0:
        if rng is None:
            raise ValueError("initial_joint_noise > 0 needs an rng")
        q = np.clip(q + rng.normal(0.0, noise, q.shape), ferl.robot.lower, ferl.robot.upper)
    for name, value in zip(ferl.robot.joint_names, q, strict=True):
        ferl.plant.GetJointByName(name, ferl.model).set_angle(plant_context, value)
    ferl.plant.SetFreeBodyPose(plant_context, ferl.trunk(), initial_trunk_pose(ferl, q))
    ferl.plant.SetVelocities(plant_context, ferl.model, np.zeros(ferl.plant.num_velocities(ferl.model)))


def graphviz(ferl: FerlDiagram, max_depth: int = 1) -> str:
    """The diagram as Graphviz DOT text."""
    return ferl.diagram.GetGraphvizString(max_depth=max_depth)


def write_diagram_files(out_dir: Path, scenario: Scenario | None = None) -> list[Path]:
    """Write DOT (and SVG when Graphviz's ``dot`` exists) for the training and closed-loop
    diagrams. Returns the files written."""
    import pydot

    scenario = scenario or Scenario()
    variants = {
        "ferl_training": build_diagram(scenario, action_source="port"),
        "ferl_closed_loop": build_diagram(
            scenario, action_source="policy", policy=lambda obs: np.zeros(10)),
    }
    written = []
    has_dot = shutil.which("dot") is not None
    for name, ferl in variants.items():
        dot_text = graphviz(ferl)
        dot_path = out_dir / f"{name}.dot"
        atomic_write_text(dot_path, dot_text)
        written.append(dot_path)
        if has_dot:
            (graph,) = pydot.graph_from_dot_data(dot_text)
            svg_path = out_dir / f"{name}.svg"
            atomic_write_text(svg_path, graph.create_svg().decode())
            written.append(svg_path)
    if not has_dot:
        print("diagram: Graphviz 'dot' not found; wrote DOT only and skipped SVG "
              "(install it with: apt-get install graphviz)", file=sys.stderr)
    return written


def _write(args: argparse.Namespace) -> int:
    from drake_ferl.cli import check_output_dir

    check_output_dir(args.out)
    scenario = Scenario()
    if args.sdf:
        sim = with_overrides(scenario.sim, sdf=str(args.sdf.resolve()))
        scenario = dataclasses.replace(scenario, sim=sim)
    for path in write_diagram_files(args.out, scenario):
        print(f"wrote {path}")
    return 0


def main(argv: list[str] | None = None) -> int:
    from drake_ferl.cli import run_main

    parser = argparse.ArgumentParser(prog="python -m drake_ferl.diagram",
                                     description="Write the FERL systems diagram as DOT and SVG.")
    parser.add_argument("--out", type=Path, default=Path("diagrams"), help="output folder")
    parser.add_argument("--sdf", type=Path, help="robot model (default: sdf/khr3hv.sdf)")
    return run_main(_write, parser, argv)


if __name__ == "__main__":
    sys.exit(main())
