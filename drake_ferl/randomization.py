"""Domain randomisation of a training episode: what ``RandomizationConfig`` draws, and how it
reaches the Drake diagram.

Every episode with ``env.randomization.enabled`` draws, from the episode's own generator after
its pushes and initial joint noise (so an episode without randomisation draws exactly what it
did before):

- the ground's friction coefficients (static and dynamic), scaled alike. Drake combines the
  ground's and a sole sphere's coefficients (2 mu1 mu2 / (mu1 + mu2)), so the friction at the
  foot changes by less than the scale;
- the trunk's mass, with its rotational inertia scaled alike, and its centre of mass moved by
  up to ``trunk_com_offset`` along each of the trunk's axes;
- each servo's kp and kd, joint by joint;
- whether the episode's actions reach the adder one control step late (``latency_steps``).

The trunk's inertia is a parameter of the plant's context and the ground's friction a
proximity property in SceneGraph's context; the servo gains live on the plant's actuators
(``DomainRandomizer``). Randomising an episode rebuilds nothing, and every episode sets every
quantity, so nothing carries over from one episode to the next.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from drake_ferl.config import RandomizationConfig
from drake_ferl.diagram import FerlDiagram


@dataclasses.dataclass(frozen=True)
class EpisodeDomain:
    """One episode's draw."""

    ground_friction_scale: float
    trunk_mass_scale: float
    trunk_com_offset: tuple[float, float, float]  # m, in the trunk's frame
    servo_kp_scale: tuple[float, ...]  # per joint, in the robot's joint order
    servo_kd_scale: tuple[float, ...]
    latency_steps: int  # 0 or 1 control steps of extra action latency

    @classmethod
    def nominal(cls, num_joints: int) -> EpisodeDomain:
        """The model as it is: no randomisation."""
        return cls(1.0, 1.0, (0.0, 0.0, 0.0), (1.0,) * num_joints, (1.0,) * num_joints, 0)


def sample_domain(rng: np.random.Generator, config: RandomizationConfig,
                  num_joints: int) -> EpisodeDomain:
    """One episode's draw, in a fixed order: friction, mass, CoM, kp, kd, latency."""
    friction = float(rng.uniform(*config.ground_friction_scale))
    mass = float(rng.uniform(*config.trunk_mass_scale))
    offset = rng.uniform(-config.trunk_com_offset, config.trunk_com_offset, 3)
    kp = rng.uniform(*config.servo_kp_scale, num_joints)
    kd = rng.uniform(*config.servo_kd_scale, num_joints)
    late = bool(rng.uniform() < config.latency_probability)
    return EpisodeDomain(friction, mass, tuple(float(v) for v in offset),
                         tuple(float(v) for v in kp), tuple(float(v) for v in kd), int(late))


class DomainRandomizer:
    """Applies episode draws to one diagram, relative to the model's own values.

    The mass, centre of mass and ground friction are set in the episode's context. The servo
    gains are not context parameters in pydrake (``JointActuator.set_controller_gains`` takes
    no context), so they are set on the plant's actuators, which the discrete solver reads at
    every step; each episode sets all of them, the nominal draw restoring the SDF's gains.
    """

    def __init__(self, ferl: FerlDiagram) -> None:
        plant = ferl.plant
        self.ferl = ferl
        self.actuators = [plant.get_joint_actuator(i)
                          for i in plant.GetJointActuatorIndices(ferl.model)]
        self.joint_of = [ferl.robot.joint_names.index(a.joint().name()) for a in self.actuators]
        self.nominal_gains = [(a.get_controller_gains().p, a.get_controller_gains().d)
                              for a in self.actuators]
        self.terrain = terrain_geometries(ferl)

    def apply(self, root_context, domain: EpisodeDomain) -> None:
        """Set ``domain`` in ``root_context`` (whose defaults were just set) and the servos."""
        from pydrake.geometry import RoleAssign
        from pydrake.multibody.plant import CoulombFriction
        from pydrake.multibody.tree import PdControllerGains, SpatialInertia

        ferl, plant = self.ferl, self.ferl.plant
        trunk = ferl.trunk()
        M = trunk.default_spatial_inertia()
        central = M.Shift(M.get_com()).CalcRotationalInertia()
        trunk.SetSpatialInertiaInBodyFrame(
            plant.GetMyMutableContextFromRoot(root_context),
            SpatialInertia.MakeFromCentralInertia(
                M.get_mass() * domain.trunk_mass_scale,
                M.get_com() + np.asarray(domain.trunk_com_offset),
                central * domain.trunk_mass_scale))
        for actuator, joint, (kp, kd) in zip(self.actuators, self.joint_of, self.nominal_gains,
                                             strict=True):
            actuator.set_controller_gains(PdControllerGains(
                p=kp * domain.servo_kp_scale[joint], d=kd * domain.servo_kd_scale[joint]))
        scene_graph = ferl.scene_graph
        sg_context = scene_graph.GetMyMutableContextFromRoot(root_context)
        inspector = scene_graph.model_inspector()
        for geometry in self.terrain:
            properties = inspector.GetProximityProperties(geometry)  # the model's own
            friction = properties.GetProperty("material", "coulomb_friction")
            changed = type(properties)(properties)
            changed.UpdateProperty("material", "coulomb_friction", CoulombFriction(
                friction.static_friction() * domain.ground_friction_scale,
                friction.dynamic_friction() * domain.ground_friction_scale))
            scene_graph.AssignRole(sg_context, plant.get_source_id(), geometry, changed,
                                   RoleAssign.kReplace)


def terrain_geometries(ferl: FerlDiagram) -> list:
    """The collision geometries that are not the robot's: the ground (and the stairs' steps)."""
    from pydrake.geometry import Role

    plant, inspector = ferl.plant, ferl.scene_graph.model_inspector()
    return [g for g in inspector.GetAllGeometryIds(Role.kProximity)
            if plant.GetBodyFromFrameId(inspector.GetFrameId(g)).model_instance() != ferl.model]
