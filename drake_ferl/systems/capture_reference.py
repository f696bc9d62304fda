"""CaptureStepReference: the reference gait with capture-point footholds (a variant)."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from drake_ferl.capture_step import MEMORY_SIZE, CaptureStepper, to_heading_frame
from drake_ferl.orientation import heading_yaw
from drake_ferl.systems.reference import ReferenceGaitSystem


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

    - ``plant_state``: the MultibodyPlant's state [q; v]; the trunk's quaternion and its
      origin's world velocity are read from it (``trunk_q`` and ``trunk_v`` index it).
    - ``q_ref``, ``v_ref`` (10 each) and ``phase`` (2): as ``ReferenceGaitSystem``'s.

    The update at t_k reads the plant state of t_k and solves the leg IK (no table: the
    footholds depend on the state). Discrete state holds the outputs, the feet's offsets and
    the gait's clock: with step timing (``capture_step.timing_gain``) the gait is played at
    its own clock, which runs ahead of the simulation's while the trunk is pushed; without
    it the clock is the simulation's time.
    """

    def __init__(self, stepper: CaptureStepper, control_period: float, state_size: int,
                 trunk_q: slice, trunk_v: slice) -> None:
        super().__init__()
        self.stepper = stepper
        self.control_period = control_period
        self._trunk_q, self._trunk_v = trunk_q, trunk_v
        gait = stepper.gait
        q0, v0 = gait.reference_and_rates(0.0)
        self._phase_of = ReferenceGaitSystem.phase_features
        self._q_index = self.DeclareDiscreteState(BasicVector(q0))
        self._v_index = self.DeclareDiscreteState(BasicVector(v0))
        self._phase_index = self.DeclareDiscreteState(BasicVector(self._phase_of(gait, 0.0)))
        self._memory_index = self.DeclareDiscreteState(BasicVector(np.zeros(MEMORY_SIZE)))
        self._clock_index = self.DeclareDiscreteState(BasicVector(np.zeros(1)))
        self.timing = stepper.config.timing_gain > 0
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
        quaternion = plant_state[self._trunk_q][:4]
        v_world = plant_state[self._trunk_v][3:5]
        measured = to_heading_frame(v_world, heading_yaw(quaternion))
        return measured - self.stepper.nominal_trunk_velocity(t)

    def _update(self, context, discrete_state) -> None:
        state = self.plant_state_port.Eval(context)
        memory = context.get_discrete_state(self._memory_index).get_value()
        t = context.get_time()
        if self.timing:  # the gait's own clock, advanced at the last step's rate below
            t = self.gait_clock(context)
        error = self.velocity_error(t, state)
        old, targets, memory = self.stepper.update(t, error, memory)
        q, v = self.stepper.reference_and_rates(t, old, targets)
        rate = self.stepper.clock_rate(error) if self.timing else 1.0
        discrete_state.get_mutable_vector(self._clock_index).SetFromVector(
            [t + rate * self.control_period])
        discrete_state.get_mutable_vector(self._q_index).SetFromVector(q)
        discrete_state.get_mutable_vector(self._v_index).SetFromVector(rate * v)
        discrete_state.get_mutable_vector(self._phase_index).SetFromVector(
            self._phase_of(self.stepper.gait, t))
        discrete_state.get_mutable_vector(self._memory_index).SetFromVector(memory)
