"""ObservationSystem: the paper's 20 observations (Table II) from the plant state."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from drake_ferl.robot import TRUNK_BODY

# Table II, in order: joint angles (10), trunk quaternion (4), trunk angular velocity (3),
# trunk velocity (3).
OBSERVATION_GROUPS = (("joint_angles", 10), ("trunk_quaternion", 4),
                      ("trunk_angular_velocity", 3), ("trunk_velocity", 3))
PHASE_FEATURES = 2  # [sin, cos] of the gait phase
# Generous physical bounds per group (|value| <=), for the Gymnasium observation space. Joint
# angles stay within +-pi; a trunk faster than these has left the simulation's valid range.
OBSERVATION_BOUNDS = {"joint_angles": np.pi, "trunk_quaternion": 1.0,
                      "trunk_angular_velocity": 50.0, "trunk_velocity": 10.0, "phase": 1.0}


def observation_size(include_phase: bool = False) -> int:
    """Length of the observation vector."""
    return sum(n for _, n in OBSERVATION_GROUPS) + (PHASE_FEATURES if include_phase else 0)


def observation_bound(include_phase: bool = False) -> np.ndarray:
    """Per-entry bound b of the observation: every entry lies in [-b, b]."""
    groups = [*OBSERVATION_GROUPS, *((("phase", PHASE_FEATURES),) if include_phase else ())]
    return np.concatenate([np.full(n, OBSERVATION_BOUNDS[name]) for name, n in groups])


class ObservationSystem(LeafSystem):
    """Selects Table II's observations from the plant state, with optional extra features.

    .. pydrake_system::

        name: ObservationSystem
        input_ports:
        - plant_state
        - phase      (only with include_phase)
        output_ports:
        - observation

    - ``plant_state``: the MultibodyPlant's full state [q; v].
    - ``phase`` (2): [sin, cos] of the gait phase from the reference system.
    - ``observation`` (20, or 22 with the phase): joint angles in SDF order (rad); the trunk
      quaternion [w, x, y, z] in the world frame, with w >= 0; the trunk's angular velocity
      and its origin's translational velocity, both in the world frame (Unity's rigid-body
      velocities, which the paper observes, are world-frame too).
    """

    def __init__(self, plant, model, joint_names, include_phase: bool = False) -> None:
        super().__init__()
        trunk = plant.GetBodyByName(TRUNK_BODY, model)
        nq = plant.num_positions()
        q_start = trunk.floating_positions_start()
        v_start = nq + trunk.floating_velocities_start_in_v()
        joints = [plant.GetJointByName(name, model) for name in joint_names]
        self.joint_indices = np.array([j.position_start() for j in joints])
        self.quaternion_indices = np.arange(q_start, q_start + 4)
        self.angular_velocity_indices = np.arange(v_start, v_start + 3)
        self.velocity_indices = np.arange(v_start + 3, v_start + 6)
        self._select = np.concatenate([self.joint_indices, self.quaternion_indices,
                                       self.angular_velocity_indices, self.velocity_indices])
        self.include_phase = include_phase
        self.size = observation_size(include_phase)
        assert self._select.size == observation_size(False)
        self.plant_state_port = self.DeclareVectorInputPort(
            "plant_state", nq + plant.num_velocities())
        tickets = {self.plant_state_port.ticket()}
        if include_phase:
            self.phase_port = self.DeclareVectorInputPort("phase", PHASE_FEATURES)
            tickets.add(self.phase_port.ticket())
        self.observation_port = self.DeclareVectorOutputPort(
            "observation", BasicVector(self.size), self._calc, prerequisites_of_calc=tickets)

    def observe(self, plant_state: np.ndarray) -> np.ndarray:
        """Table II's 20 numbers from a full plant state vector."""
        obs = plant_state[self._select].copy()
        if obs[10] < 0:  # q and -q are the same rotation; keep the observation continuous
            obs[10:14] *= -1
        return obs

    def _calc(self, context, output) -> None:
        obs = self.observe(self.plant_state_port.Eval(context))
        if self.include_phase:
            obs = np.concatenate([obs, self.phase_port.Eval(context)])
        output.SetFromVector(obs)
