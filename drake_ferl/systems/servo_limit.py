"""TorqueSpeedServo: the servo's torque-speed line on Drake's built-in joint PD (a variant).

Drake's joint PD gives tau = clip(kp (q_cmd - q) + kd (v_cmd - v), -tau_s, tau_s): it caps
the torque, not the speed, so a joint that lags its command catches up faster than the real
servo can (analysis/servo_speed/). A DC servo's torque falls linearly with its speed, to zero
at the no-load speed w0 = tau_s / kd_motor. This block rewrites the PD's desired state so that
the same PD obeys that line: it sends

    q_cmd' = q + clip(q_cmd - q + (kd / kp) v_cmd, -tau_s / kp, tau_s / kp),   v_cmd' = 0,

so tau = clip(u - kd v, -tau_s, tau_s) with u = kp (q_cmd - q) + kd v_cmd clipped to
[-tau_s, tau_s]. Where |u| <= tau_s this is the PD unchanged; where the PD would have pushed
harder, the torque in the direction of motion is at most tau_s (1 - v / w0) with
w0 = tau_s / kd, which for the KHR-3HV's gains (kp 20 N m/rad, kd 0.18 N m s/rad,
tau_s 1.373 N m) is 7.63 rad/s against the servo's rated 7.48. Braking torque stays at the
effort limit. External forces (a foot's impact) can still drive a joint faster.

It is a Diagram of Drake's C++ primitives (the plant reads it at every physics step).

.. pydrake_system::

    name: TorqueSpeedServo
    input_ports:
    - desired_state
    - plant_state
    output_ports:
    - limited_desired_state

- ``desired_state`` (2n): [q_cmd; v_cmd], the WeightedAdder's output.
- ``plant_state`` (nq + nv): the MultibodyPlant's state [q; v].
- ``limited_desired_state`` (2n): [q_cmd'; 0] for the plant's desired-state input.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Adder, ConstantVectorSource, MatrixGain, Multiplexer, Saturation


def limited_command(q_cmd: ArrayLike, v_cmd: ArrayLike, q: ArrayLike, kp: ArrayLike,
                    kd: ArrayLike, effort: ArrayLike) -> np.ndarray:
    """The block's q_cmd' in numpy (v_cmd' is 0): q + clip(q_cmd - q + kd/kp v_cmd, +-tau/kp)."""
    q, kp, kd, effort = (np.asarray(x, dtype=float) for x in (q, kp, kd, effort))
    error = np.asarray(q_cmd) - q + kd / kp * np.asarray(v_cmd)
    return q + np.clip(error, -effort / kp, effort / kp)


def no_load_speed(kd: ArrayLike, effort: ArrayLike) -> np.ndarray:
    """Per joint, the speed at which the limited PD's driving torque reaches zero (rad/s)."""
    return np.asarray(effort, dtype=float) / np.asarray(kd, dtype=float)


class TorqueSpeedServo(Diagram):
    """Rewrites the desired state so that the plant's joint PD follows a torque-speed line."""

    def __init__(self, plant, model, joint_names: tuple[str, ...]) -> None:
        super().__init__()
        joints = [plant.GetJointByName(name, model) for name in joint_names]
        actuators = {plant.get_joint_actuator(i).joint().name(): plant.get_joint_actuator(i)
                     for i in plant.GetJointActuatorIndices(model)}
        gains = [actuators[name].get_controller_gains() for name in joint_names]
        self.kp = np.array([g.p for g in gains])
        self.kd = np.array([g.d for g in gains])
        self.effort = np.array([actuators[name].effort_limit() for name in joint_names])
        n, nx = len(joints), plant.num_multibody_states()
        select_q = np.zeros((n, nx))
        select_q[np.arange(n), [j.position_start() for j in joints]] = 1.0
        # error = q_cmd + (kd / kp) v_cmd - q, from [q_cmd; v_cmd] and the plant state
        from_command = np.hstack([np.eye(n), np.diag(self.kd / self.kp)])
        builder = DiagramBuilder()
        command_part = builder.AddNamedSystem("command_error", MatrixGain(from_command))
        minus_q = builder.AddNamedSystem("minus_q", MatrixGain(-select_q))
        error = builder.AddNamedSystem("error", Adder(2, n))
        clip = builder.AddNamedSystem("clip_error", Saturation(-self.effort / self.kp,
                                                               self.effort / self.kp))
        plus_q = builder.AddNamedSystem("plus_q", MatrixGain(select_q))
        q_cmd = builder.AddNamedSystem("q_plus_clipped_error", Adder(2, n))
        zero = builder.AddNamedSystem("zero_velocity", ConstantVectorSource(np.zeros(n)))
        stack = builder.AddNamedSystem("stack_q_v", Multiplexer([n, n]))
        builder.Connect(command_part.get_output_port(), error.get_input_port(0))
        builder.Connect(minus_q.get_output_port(), error.get_input_port(1))
        builder.Connect(error.get_output_port(), clip.get_input_port())
        builder.Connect(clip.get_output_port(), q_cmd.get_input_port(0))
        builder.Connect(plus_q.get_output_port(), q_cmd.get_input_port(1))
        builder.Connect(q_cmd.get_output_port(), stack.get_input_port(0))
        builder.Connect(zero.get_output_port(), stack.get_input_port(1))
        builder.ExportInput(command_part.get_input_port(), "desired_state")
        state_in = builder.ExportInput(minus_q.get_input_port(), "plant_state")
        builder.ConnectInput(state_in, plus_q.get_input_port())
        builder.ExportOutput(stack.get_output_port(), "limited_desired_state")
        builder.BuildInto(self)
        self.desired_state_port = self.GetInputPort("desired_state")
        self.plant_state_port = self.GetInputPort("plant_state")
        self.limited_desired_state_port = self.GetOutputPort("limited_desired_state")

    @property
    def no_load_speed(self) -> np.ndarray:
        """Per joint (rad/s): effort limit / kd."""
        return no_load_speed(self.kd, self.effort)
