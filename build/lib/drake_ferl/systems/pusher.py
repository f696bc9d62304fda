"""Pusher: applies a schedule of timed forces to the trunk (the paper's random pushes)."""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np
from pydrake.common.cpp_param import List
from pydrake.common.value import Value
from pydrake.multibody.math import SpatialForce
from pydrake.multibody.plant import ExternallyAppliedSpatialForce, ExternallyAppliedSpatialForce_
from pydrake.systems.framework import BasicVector, LeafSystem

_FIELDS = 5  # start time, duration, fx, fy, fz


@dataclasses.dataclass(frozen=True)
class Push:
    """A constant world-frame force on the trunk's centre of mass over [time, time + duration)."""

    time: float  # s
    duration: float  # s
    force: tuple[float, float, float]  # N, world frame

    @property
    def impulse(self) -> float:
        """Magnitude of the impulse (N s)."""
        return float(np.linalg.norm(self.force) * self.duration)


class Pusher(LeafSystem):
    """Applies scheduled pushes to one body.

    .. pydrake_system::

        name: Pusher
        output_ports:
        - spatial_forces

    - ``spatial_forces``: List[ExternallyAppliedSpatialForce] for the plant's
      ``applied_spatial_force`` input: the pushes active at the current time (often none).

    The schedule is a numeric parameter of up to ``max_pushes`` entries, so a reset can change
    it through ``set_schedule`` without rebuilding the diagram.
    """

    def __init__(self, body_index, p_BoBcm_B: np.ndarray, max_pushes: int = 64) -> None:
        super().__init__()
        self.body_index = body_index
        self.p_BoBcm_B = np.asarray(p_BoBcm_B, dtype=float)
        self.max_pushes = max_pushes
        self._param = self.DeclareNumericParameter(BasicVector(np.zeros(_FIELDS * max_pushes)))
        self.spatial_forces_port = self.DeclareAbstractOutputPort(
            "spatial_forces", lambda: Value[List[ExternallyAppliedSpatialForce_[float]]](),
            self._calc)

    def set_schedule(self, context, pushes: Sequence[Push]) -> None:
        if len(pushes) > self.max_pushes:
            raise ValueError(f"{len(pushes)} pushes exceed the Pusher's max_pushes={self.max_pushes}")
        table = np.zeros((self.max_pushes, _FIELDS))
        for row, push in zip(table, pushes, strict=False):
            row[:] = [push.time, push.duration, *push.force]
        context.get_mutable_numeric_parameter(self._param).SetFromVector(table.ravel())

    def schedule(self, context) -> list[Push]:
        table = context.get_numeric_parameter(self._param).value().reshape(self.max_pushes, _FIELDS)
        return [Push(r[0], r[1], tuple(r[2:])) for r in table if r[1] > 0]

    def _calc(self, context, output) -> None:
        t = context.get_time()
        table = context.get_numeric_parameter(self._param).value().reshape(self.max_pushes, _FIELDS)
        active = (table[:, 1] > 0) & (table[:, 0] <= t) & (t < table[:, 0] + table[:, 1])
        forces = []
        for row in table[active]:
            force = ExternallyAppliedSpatialForce()
            force.body_index = self.body_index
            force.p_BoBq_B = self.p_BoBcm_B
            force.F_Bq_W = SpatialForce(tau=np.zeros(3), f=row[2:])
            forces.append(force)
        output.set_value(forces)
