"""ReferenceGaitSystem: the sinusoidal reference gait as a periodic discrete update."""

from __future__ import annotations

import math

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from drake_ferl.gait import SinusoidalGait


class ReferenceGaitSystem(LeafSystem):
    """Samples q_ref(t) and qdot_ref(t) of the gait at the control rate.

    .. pydrake_system::

        name: ReferenceGaitSystem
        output_ports:
        - q_ref
        - v_ref
        - phase

    - ``q_ref`` (10): joint position references in SDF joint order (rad).
    - ``v_ref`` (10): their rates (rad/s).
    - ``phase`` (2): [sin, cos] of the gait-cycle phase, for optional observation features.

    The values are held in discrete state and refreshed every ``control_period`` seconds
    (the update at time t_k stores the gait at t_k). Outputs are state outputs, so reading
    them costs no Python call. The samples are tabulated once, in one vectorised evaluation,
    so an update is a table look-up instead of an IK solve (0.87 ms a step with a stairs plan):
    when a whole number of gait cycles (up to ``MAX_TABLE_CYCLES``) is a whole number of control
    periods, the start-up ramp and those cycles, which then repeat (the default gait's 0.69 s
    cycle is 34.5 control periods, so two cycles, 69 samples, repeat); otherwise (another
    period, or a stairs plan, which never repeats) the first ``HORIZON`` seconds, past which
    each update computes its sample.
    """

    MAX_TABLE_CYCLES = 50
    HORIZON = 60.0  # s tabulated for a gait that does not repeat in whole control periods

    def __init__(self, gait: SinusoidalGait, control_period: float) -> None:
        super().__init__()
        self.gait = gait
        self.control_period = control_period
        self._table = self._tabulate()
        q0, v0, phase0 = self._sample(0.0)
        self._q_index = self.DeclareDiscreteState(BasicVector(q0))
        self._v_index = self.DeclareDiscreteState(BasicVector(v0))
        self._phase_index = self.DeclareDiscreteState(BasicVector(phase0))
        self.q_ref_port = self.DeclareStateOutputPort("q_ref", self._q_index)
        self.v_ref_port = self.DeclareStateOutputPort("v_ref", self._v_index)
        self.phase_port = self.DeclareStateOutputPort("phase", self._phase_index)
        self.DeclarePeriodicDiscreteUpdateEvent(control_period, 0.0, self._update)

    @staticmethod
    def phase_features(gait: SinusoidalGait, t: np.ndarray | float) -> np.ndarray:
        """[sin, cos] of the gait-cycle phase at ``t`` (the ``phase`` output)."""
        angle = 2.0 * np.pi * np.asarray(t) / gait.config.period
        return np.stack([np.sin(angle), np.cos(angle)], axis=-1)

    def _compute(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        q, v = self.gait.reference_and_rates(t)
        return q, v, self.phase_features(self.gait, t)

    def _tabulate(self):
        h = self.control_period
        self._cycle_steps = self._repeat_steps()
        if self._cycle_steps is None:
            count = int(math.ceil(self.HORIZON / h))
        else:
            self._periodic_from = math.ceil(self.gait.periodic_from() / h - 1e-9)
            count = self._periodic_from + self._cycle_steps
        return self._compute(np.arange(count) * h)

    def _repeat_steps(self) -> int | None:
        """Control periods after which the gait repeats exactly (None: it does not, within
        ``MAX_TABLE_CYCLES`` cycles, or never, with a stairs plan)."""
        if not math.isfinite(self.gait.periodic_from()):
            return None
        per_cycle = self.gait.config.period / self.control_period
        for cycles in range(1, self.MAX_TABLE_CYCLES + 1):
            if abs(cycles * per_cycle - round(cycles * per_cycle)) < 1e-9:
                return int(round(cycles * per_cycle))
        return None

    @property
    def repeats(self) -> bool:
        """Whether the table repeats for ever (else it covers ``HORIZON`` seconds)."""
        return self._cycle_steps is not None

    def _sample(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        k = round(t / self.control_period)
        if abs(k * self.control_period - t) < 1e-9:
            if self._cycle_steps is not None and k >= self._periodic_from + self._cycle_steps:
                k = self._periodic_from + (k - self._periodic_from) % self._cycle_steps
            if k < len(self._table[0]):
                return tuple(column[k] for column in self._table)
        return self._compute(np.asarray(t))

    def _update(self, context, discrete_state) -> None:
        q, v, phase = self._sample(context.get_time())
        discrete_state.get_mutable_vector(self._q_index).SetFromVector(q)
        discrete_state.get_mutable_vector(self._v_index).SetFromVector(v)
        discrete_state.get_mutable_vector(self._phase_index).SetFromVector(phase)
