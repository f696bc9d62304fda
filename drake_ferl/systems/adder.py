"""WeightedAdder: the FERL command q_cmd = clip(q_ref + w * S * a), or plain RL's clip(q0 + S * a)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike
from pydrake.systems.framework import BasicVector, LeafSystem


def weighted_command(q_ref: ArrayLike, action: ArrayLike, weight: float, span: ArrayLike,
                     lower: ArrayLike, upper: ArrayLike) -> np.ndarray:
    """q_cmd = clip(q_ref + weight * span * clip(action, -1, 1), lower, upper)."""
    # np.minimum/np.maximum: several times cheaper than np.clip on 10-vectors, and this runs
    # at every plant step.
    a = np.minimum(np.maximum(np.asarray(action, dtype=float), -1.0), 1.0)
    return np.minimum(np.maximum(np.asarray(q_ref) + weight * np.asarray(span) * a, lower), upper)


class WeightedAdder(LeafSystem):
    """Mixes the reference and the policy's action into the servos' desired state.

    .. pydrake_system::

        name: WeightedAdder
        input_ports:
        - q_ref      (reference mode only)
        - v_ref      (reference mode only)
        - action
        output_ports:
        - desired_state

    - ``action`` (10): the policy's action a in [-1, 1] (values outside are clipped).
    - ``desired_state`` (20): [q_cmd; v_cmd] for the plant's built-in joint PD, with
      q_cmd = clip(q_ref + w * S * a) to the joint limits and v_cmd = v_ref.
      In plain-RL mode (``reference=False``) there is no reference: q_cmd = clip(q_zero + S * a)
      about the zero pose (the paper's standing "zero point") and v_cmd = 0, with the same span S,
      so w = 1 with the reference and plain RL explore the same range.

    The output is declared to depend on the inputs only (not on time or the plant state).
    """

    def __init__(self, *, span: ArrayLike, lower: ArrayLike, upper: ArrayLike, weight: float,
                 reference: bool = True) -> None:
        super().__init__()
        self.span = np.asarray(span, dtype=float)
        self.lower = np.asarray(lower, dtype=float)
        self.upper = np.asarray(upper, dtype=float)
        self.weight = float(weight) if reference else 1.0
        self.reference = reference
        n = self.span.size
        self.action_port = self.DeclareVectorInputPort("action", n)
        tickets = {self.action_port.ticket()}
        if reference:
            self.q_ref_port = self.DeclareVectorInputPort("q_ref", n)
            self.v_ref_port = self.DeclareVectorInputPort("v_ref", n)
            tickets |= {self.q_ref_port.ticket(), self.v_ref_port.ticket()}
        self.desired_state_port = self.DeclareVectorOutputPort(
            "desired_state", BasicVector(2 * n), self._calc, prerequisites_of_calc=tickets)
        self._zeros = np.zeros(n)

    def command(self, q_ref: ArrayLike, action: ArrayLike) -> np.ndarray:
        return weighted_command(q_ref, action, self.weight, self.span, self.lower, self.upper)

    def _calc(self, context, output) -> None:
        action = self.action_port.Eval(context)
        if self.reference:
            q = self.command(self.q_ref_port.Eval(context), action)
            v = self.v_ref_port.Eval(context)
        else:
            q = self.command(self._zeros, action)
            v = self._zeros
        output.SetFromVector(np.concatenate([q, v]))
