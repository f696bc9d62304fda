"""WeightedAdder: the FERL command q_cmd = clip(q_ref + w * S * a), or plain RL's clip(q0 + S * a).

It is a small Diagram of Drake's C++ primitives, not a Python LeafSystem: the plant reads its
output at every physics step, and a C++ block costs no Python call there (``bench`` measured
the closed-loop diagram ~10 % faster than with the former Python adder).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Adder, ConstantVectorSource, MatrixGain, Multiplexer, Saturation


def weighted_command(q_ref: ArrayLike, action: ArrayLike, weight: float, span: ArrayLike,
                     lower: ArrayLike, upper: ArrayLike) -> np.ndarray:
    """q_cmd = clip(q_ref + weight * span * clip(action, -1, 1), lower, upper), in numpy."""
    a = np.clip(np.asarray(action, dtype=float), -1.0, 1.0)
    return np.clip(np.asarray(q_ref) + weight * np.asarray(span) * a, lower, upper)


class WeightedAdder(Diagram):
    """Mixes the reference and the policy's action into the servos' desired state.

    .. pydrake_system::

        name: WeightedAdder
        input_ports:
        - action
        - q_ref      (reference mode only)
        - v_ref      (reference mode only)
        output_ports:
        - desired_state

    - ``action`` (10): the policy's action a in [-1, 1] (values outside are clipped).
    - ``desired_state`` (20): [q_cmd; v_cmd] for the plant's built-in joint PD, with
      q_cmd = clip(q_ref + w * S * a) to the joint limits and v_cmd = v_ref.
      In plain-RL mode (``reference=False``) there is no reference: q_cmd = clip(q_zero + S * a)
      about the zero pose (the paper's standing "zero point") and v_cmd = 0, with the same span S,
      so w = 1 with the reference and plain RL explore the same range.

    Inside: Saturation(-1, 1) -> MatrixGain(diag(w S)) -> Adder(+ q_ref) ->
    Saturation(joint limits) -> Multiplexer([q_cmd, v_ref]).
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
        builder = DiagramBuilder()
        clip_action = builder.AddNamedSystem("clip_action", Saturation(-np.ones(n), np.ones(n)))
        scale = builder.AddNamedSystem("weight_times_span",
                                       MatrixGain(np.diag(self.weight * self.span)))
        total = builder.AddNamedSystem("q_ref_plus_correction", Adder(2, n))
        clip_joints = builder.AddNamedSystem("clip_to_joint_limits",
                                             Saturation(self.lower, self.upper))
        stack = builder.AddNamedSystem("stack_q_v", Multiplexer([n, n]))
        builder.Connect(clip_action.get_output_port(), scale.get_input_port())
        builder.Connect(scale.get_output_port(), total.get_input_port(1))
        builder.Connect(total.get_output_port(), clip_joints.get_input_port())
        builder.Connect(clip_joints.get_output_port(), stack.get_input_port(0))
        builder.ExportInput(clip_action.get_input_port(), "action")
        if reference:
            builder.ExportInput(total.get_input_port(0), "q_ref")
            builder.ExportInput(stack.get_input_port(1), "v_ref")
        else:
            zero = builder.AddNamedSystem("zero_pose", ConstantVectorSource(np.zeros(n)))
            builder.Connect(zero.get_output_port(), total.get_input_port(0))
            builder.Connect(zero.get_output_port(), stack.get_input_port(1))
        builder.ExportOutput(stack.get_output_port(), "desired_state")
        builder.BuildInto(self)
        self.action_port = self.GetInputPort("action")
        if reference:
            self.q_ref_port = self.GetInputPort("q_ref")
            self.v_ref_port = self.GetInputPort("v_ref")
        self.desired_state_port = self.GetOutputPort("desired_state")

    def command(self, q_ref: ArrayLike, action: ArrayLike) -> np.ndarray:
        """What the diagram computes, in numpy (for checks and offline use)."""
        return weighted_command(q_ref, action, self.weight, self.span, self.lower, self.upper)
