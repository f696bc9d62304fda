"""CaptureStepReference: the reference gait with capture-point footholds (a variant)."""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from drake_ferl.capture_step import MEMORY_SIZE, CaptureStepper, to_heading_frame
from drake_ferl.orientation import heading_yaw, roll_pitch_yaw
from drake_ferl.systems.reference import ReferenceGaitSystem


@dataclasses.dataclass
class CaptureStepMemory:
    """What the capture-step reference carries from one control update to the next: the
    feet's offsets and targets (``capture_step.MEMORY_SIZE``) and the gait's clock (s)."""

    offsets: np.ndarray
    clock: float = 0.0

    @classmethod
    def start(cls) -> CaptureStepMemory:
        return cls(np.zeros(MEMORY_SIZE))


class CaptureStepUpdate:
    """One control update of the capture-step reference, engine-free: from the plant state
    [q; v] (Drake's order) at t_k and the memory, q_ref, v_ref, the phase features and the
    next memory. ``CaptureStepReference`` runs it in Drake; ``sim2sim`` in MuJoCo."""

    def __init__(self, stepper: CaptureStepper, control_period: float, trunk_q: slice,
                 trunk_v: slice) -> None:
        self.stepper = stepper
        self.control_period = control_period
        self._trunk_q, self._trunk_v = trunk_q, trunk_v
        self.timing = stepper.config.timing_gain > 0 or stepper.config.reverse_gain > 0

    def velocity_error(self, t: float, plant_state: np.ndarray) -> np.ndarray:
        """Measured minus planned horizontal trunk velocity, in the trunk's heading frame."""
        quaternion = plant_state[self._trunk_q][:4]
        v_world = plant_state[self._trunk_v][3:5]
        measured = to_heading_frame(v_world, heading_yaw(quaternion))
        return measured - self.stepper.nominal_trunk_velocity(t)

    def __call__(self, t_sim: float, plant_state: np.ndarray, memory: CaptureStepMemory
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray, CaptureStepMemory]:
        # with step timing the gait plays at its own clock, advanced at this step's rate
        t = memory.clock if self.timing else t_sim
        error = self.velocity_error(t, plant_state)
        old, targets, offsets = self.stepper.update(t, error, memory.offsets)
        roll = (roll_pitch_yaw(plant_state[self._trunk_q][:4])[0]
                if self.stepper.config.roll_lift_gain > 0 else 0.0)
        q, v = self.stepper.reference_and_rates(t, old, targets, roll)
        rate = self.stepper.clock_rate(error) if self.timing else 1.0
        phase = ReferenceGaitSystem.phase_features(self.stepper.gait, t)
        return q, rate * v, phase, CaptureStepMemory(offsets, t + rate * self.control_period)


class CaptureStepReference(LeafSystem):
    """Samples q_ref and qdot_ref at the control rate, with each swing foot's landing point
    moved by the capture-point offset of the trunk's measured velocity error
    (``drake_ferl.capture_step``). The paper's reference (``ReferenceGaitSystem``) is a
    function of time; this one also reads the plant, so it is feedback, not feedforward.

    .. pydrake_system::

        name: CaptureStepReference
        input_ports:
        - plant_state
        output_ports:
        - q_ref
        - v_ref
        - phase

    - ``plant_state``: the MultibodyPlant's state [q; v]; the trunk's quaternion (its
      heading, and its roll for ``roll_lift_gain``) and its origin's world velocity are read
      from it (``trunk_q`` and ``trunk_v`` index it).
    - ``q_ref``, ``v_ref`` (10 each) and ``phase`` (2): as ``ReferenceGaitSystem``'s.

    The update at t_k reads its ``plant_state`` input and solves the leg IK (no table: the
    footholds depend on the state); in this diagram that input already holds the state after
    the plant's step from t_k (measured: tests/test_sim2sim.py, which ``sim2sim`` follows).
    Discrete state holds the outputs, the feet's offsets and the gait's clock: with step
    timing (``capture_step.timing_gain``) the gait is played at its own clock, which runs
    ahead of the simulation's while the trunk is pushed; without it the clock is the
    simulation's time.
    """

    def __init__(self, stepper: CaptureStepper, control_period: float, state_size: int,
                 trunk_q: slice, trunk_v: slice) -> None:
        super().__init__()
        self.stepper = stepper
        self.control_period = control_period
        self.control_update = CaptureStepUpdate(stepper, control_period, trunk_q, trunk_v)
        gait = stepper.gait
        q0, v0 = gait.reference_and_rates(0.0)
        start = CaptureStepMemory.start()
        self._q_index = self.DeclareDiscreteState(BasicVector(q0))
        self._v_index = self.DeclareDiscreteState(BasicVector(v0))
        self._phase_index = self.DeclareDiscreteState(
            BasicVector(ReferenceGaitSystem.phase_features(gait, 0.0)))
        self._memory_index = self.DeclareDiscreteState(BasicVector(start.offsets))
        self._clock_index = self.DeclareDiscreteState(BasicVector([start.clock]))
        self.plant_state_port = self.DeclareVectorInputPort("plant_state", state_size)
        self.q_ref_port = self.DeclareStateOutputPort("q_ref", self._q_index)
        self.v_ref_port = self.DeclareStateOutputPort("v_ref", self._v_index)
        self.phase_port = self.DeclareStateOutputPort("phase", self._phase_index)
        self.DeclarePeriodicDiscreteUpdateEvent(control_period, 0.0, self._update)

    def gait_clock(self, context) -> float:
        """The gait time (s) at which the next control update samples the gait: with step
        timing it runs ahead of the simulation's while the trunk is pushed."""
        return float(context.get_discrete_state(self._clock_index).get_value()[0])

    def velocity_error(self, t: float, plant_state: np.ndarray) -> np.ndarray:
        """Measured minus planned horizontal trunk velocity, in the trunk's heading frame."""
        return self.control_update.velocity_error(t, plant_state)

    def _update(self, context, discrete_state) -> None:
        memory = CaptureStepMemory(context.get_discrete_state(self._memory_index).get_value(),
                                   self.gait_clock(context))
        q, v, phase, memory = self.control_update(
            context.get_time(), self.plant_state_port.Eval(context), memory)
        discrete_state.get_mutable_vector(self._clock_index).SetFromVector([memory.clock])
        discrete_state.get_mutable_vector(self._q_index).SetFromVector(q)
        discrete_state.get_mutable_vector(self._v_index).SetFromVector(v)
        discrete_state.get_mutable_vector(self._phase_index).SetFromVector(phase)
        discrete_state.get_mutable_vector(self._memory_index).SetFromVector(memory.offsets)
