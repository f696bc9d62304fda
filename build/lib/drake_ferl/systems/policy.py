"""PolicySystem: a trained policy (observation in, action out) as a periodic discrete update."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

PolicyFn = Callable[[np.ndarray], np.ndarray]


class PolicySystem(LeafSystem):
    """Runs ``policy`` on the observation every ``control_period`` seconds and holds its action.

    .. pydrake_system::

        name: PolicySystem
        input_ports:
        - observation
        output_ports:
        - action

    - ``observation`` (num_observations): raw observation, as the ObservationSystem gives it.
      ``policy`` applies its own normalisation (see ``drake_ferl.policy_io.load_policy``).
    - ``action`` (num_actions): the last action, clipped to [-1, 1]; zero before the first
      update.
    """

    def __init__(self, policy: PolicyFn, num_observations: int, num_actions: int,
                 control_period: float) -> None:
        super().__init__()
        self.policy = policy
        self.num_actions = num_actions
        self.observation_port = self.DeclareVectorInputPort("observation", num_observations)
        self._action_index = self.DeclareDiscreteState(BasicVector(np.zeros(num_actions)))
        self.action_port = self.DeclareStateOutputPort("action", self._action_index)
        self.DeclarePeriodicDiscreteUpdateEvent(control_period, 0.0, self._update)

    def _update(self, context, discrete_state) -> None:
        action = np.asarray(self.policy(self.observation_port.Eval(context)), dtype=float)
        if action.shape != (self.num_actions,):
            raise ValueError(f"policy returned an action of shape {action.shape}, "
                             f"expected ({self.num_actions},)")
        discrete_state.get_mutable_vector(self._action_index).SetFromVector(
            np.clip(action, -1.0, 1.0))
