"""TorqueSpeedServo: the servo's torque-speed line on Drake's built-in joint PD (a variant).

Drake's joint PD gives tau = clip(kp (q_d - q) + kd (v_d - v), -tau_s, tau_s): it caps the
torque, not the speed, so a joint that lags its command catches up faster than the real servo
can (analysis/servo_speed/). A DC servo's driving torque falls linearly with its speed, to
zero at its no-load speed w0 (the SDF's velocity limit, 7.48 rad/s): tau <= tau_s (1 - v/w0)
in the direction of motion. This block rewrites the PD's desired state so that the same PD
obeys that line and is unchanged inside it.

The discrete plant integrates the PD implicitly: over a step of h, tau = kp (q_d - q_n) +
kd v_d - (kd + kp h) v, with v the step's new velocity. With the PD's drive
e = q_cmd - q + (kd / kp) v_cmd and beta = kd + kp h - tau_s / w0, the block sends

    q_d = q + (beta / kp) v + clip(e - (beta / kp) v, -tau_s / kp, tau_s / kp),   v_d = 0,

so that inside the clip q_d = q_cmd + (kd / kp) v_cmd, the PD as it was, and at the clip
tau = +-tau_s + beta v - (kd + kp h) v = +-tau_s - (tau_s / w0) v: the line (to the change of
v within one step). Braking torque stays at the effort limit. External forces (a foot's
impact) can still drive a joint faster.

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
- ``limited_desired_state`` (2n): [q_d; 0] for the plant's desired-state input.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Adder, ConstantVectorSource, MatrixGain, Multiplexer, Saturation


def speed_slope(kp: ArrayLike, kd: ArrayLike, effort: ArrayLike, no_load_speed: ArrayLike,
                implicit_step: float) -> np.ndarray:
    """beta = kd + kp h - effort / w0 per joint: the damping that the PD (implicit over a step
    of h; h = 0 for an explicit one) has beyond the servo's line."""
    kp, kd, effort, w0 = (np.asarray(x, dtype=float) for x in (kp, kd, effort, no_load_speed))
    return kd + kp * implicit_step - effort / w0


def limited_command(q_cmd: ArrayLike, v_cmd: ArrayLike, q: ArrayLike, v: ArrayLike,
                    kp: ArrayLike, kd: ArrayLike, effort: ArrayLike, beta: ArrayLike
                    ) -> np.ndarray:
    """The block's q_d in numpy (its v_d is 0): q + s + clip(e - s, +-effort / kp), with the
    PD's drive e = q_cmd - q + (kd / kp) v_cmd and s = (beta / kp) v."""
    q, v, kp, kd, effort, beta = (np.asarray(x, dtype=float)
                                  for x in (q, v, kp, kd, effort, beta))
    shift = beta / kp * v
    error = np.asarray(q_cmd) - q + kd / kp * np.asarray(v_cmd)
    return q + shift + np.clip(error - shift, -effort / kp, effort / kp)


class TorqueSpeedServo(Diagram):
    """Rewrites the desired state so that the plant's joint PD follows a torque-speed line."""

    def __init__(self, plant, model, joint_names: tuple[str, ...]) -> None:
        super().__init__()
        if not plant.time_step() > 0:
            raise ValueError("TorqueSpeedServo needs a discrete plant (its PD is implicit)")
        joints = [plant.GetJointByName(name, model) for name in joint_names]
        actuators = {plant.get_joint_actuator(i).joint().name(): plant.get_joint_actuator(i)
                     for i in plant.GetJointActuatorIndices(model)}
        gains = [actuators[name].get_controller_gains() for name in joint_names]
        self.kp = np.array([g.p for g in gains])
        self.kd = np.array([g.d for g in gains])
        self.effort = np.array([actuators[name].effort_limit() for name in joint_names])
        self.no_load_speed = np.array([j.velocity_upper_limits()[0] for j in joints])
        self.beta = speed_slope(self.kp, self.kd, self.effort, self.no_load_speed,
                                plant.time_step())
        n, nx, nq = len(joints), plant.num_multibody_states(), plant.num_positions()
        select_q = np.zeros((n, nx))
        select_q[np.arange(n), [j.position_start() for j in joints]] = 1.0
        select_v = np.zeros((n, nx))
        select_v[np.arange(n), [nq + j.velocity_start() for j in joints]] = 1.0
        # state part s = q + (beta / kp) v; the clipped error e - (beta / kp) v is the drive
        # e = q_cmd + (kd / kp) v_cmd - q less (beta / kp) v
        from_state = select_q + np.diag(self.beta / self.kp) @ select_v
        from_command = np.hstack([np.eye(n), np.diag(self.kd / self.kp)])
        builder = DiagramBuilder()
        command_part = builder.AddNamedSystem("command_error", MatrixGain(from_command))
        minus_state = builder.AddNamedSystem("minus_state_part", MatrixGain(-from_state))
        error = builder.AddNamedSystem("error", Adder(2, n))
        clip = builder.AddNamedSystem("clip_error", Saturation(-self.effort / self.kp,
                                                               self.effort / self.kp))
        plus_state = builder.AddNamedSystem("plus_state_part", MatrixGain(from_state))
        q_desired = builder.AddNamedSystem("state_part_plus_clipped_error", Adder(2, n))
        zero = builder.AddNamedSystem("zero_velocity", ConstantVectorSource(np.zeros(n)))
        stack = builder.AddNamedSystem("stack_q_v", Multiplexer([n, n]))
        builder.Connect(command_part.get_output_port(), error.get_input_port(0))
        builder.Connect(minus_state.get_output_port(), error.get_input_port(1))
        builder.Connect(error.get_output_port(), clip.get_input_port())
        builder.Connect(clip.get_output_port(), q_desired.get_input_port(0))
        builder.Connect(plus_state.get_output_port(), q_desired.get_input_port(1))
        builder.Connect(q_desired.get_output_port(), stack.get_input_port(0))
        builder.Connect(zero.get_output_port(), stack.get_input_port(1))
        builder.ExportInput(command_part.get_input_port(), "desired_state")
        state_in = builder.ExportInput(minus_state.get_input_port(), "plant_state")
        builder.ConnectInput(state_in, plus_state.get_input_port())
        builder.ExportOutput(stack.get_output_port(), "limited_desired_state")
        builder.BuildInto(self)
        self.desired_state_port = self.GetInputPort("desired_state")
        self.plant_state_port = self.GetInputPort("plant_state")
        self.limited_desired_state_port = self.GetOutputPort("limited_desired_state")
