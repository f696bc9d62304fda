"""``python -m drake_ferl.sim2sim RUN_DIR... [--reference-only] --engine mujoco``: the same
policy, reference gait and episodes in a second simulator, beside Drake's.

MuJoCo runs the model that ``mujoco_model`` generates from the SDF. Drake's plant steps 5 ms;
MuJoCo takes ``substeps`` steps of its own in each of those (default ``DEFAULT_SUBSTEPS``:
0.05 ms), with the servo command and any push held over the 5 ms step as Drake holds them.
MuJoCo needs a fine step for this small robot (its servo stiffness is explicit, its links
light): at 5 ms even the default reference alone falls (2.17 s on average, 3 seeds); at 1 ms
it walks, but the fast gait alone and its walker fall within 1-11 s, and from 0.25 ms on both
walk 5 of 5 x 25 s; the walkers without double support keep changing down to 0.05 ms, where
the two finest steps tried agree (``analysis/sim2sim/step_convergence/``; ``--substeps 5``
gives 1 ms, ``1`` gives 5 ms).
The controller runs exactly as in the Drake diagram:

- every control period (20 ms) at t_k: q_ref(t_k), v_ref(t_k) of the gait; Table II's
  observation of the state at t_k (``ObservationSystem.observe``, on the state mapped to
  Drake's order); the policy's action; q_cmd = clip(q_ref + w S a) (``WeightedAdder.command``);
- that command reaches the servos one plant step later, as in the diagram, where the plant
  step starting at t_k still sees the command of t_(k-1);
- the servo is the generated PD actuator (Drake's gains and effort clamp);
- pushes: the episode's schedule (``env.episode_pushes``, drawn from the same seed first) as a
  force at the trunk's centre of mass (``xfrc_applied``), active over [time, time + duration);
- the initial state is the Drake diagram's for the same seed (``set_initial_state``), copied;
- each control step is judged by ``rollout.judge_step``: the same fall test, reward terms,
  fall charge, goal and saturation grace as the env and ``evaluate``.

A policy is a run folder (read by the safe loader) or an exported ``FILE.onnx`` (run by
onnxruntime, with the scenario from the file's metadata and the task's default reward).

The JSON holds, per engine, what ``evaluate`` writes (the same per-episode keys, the same
seeds), so the two engines' rows can be compared episode by episode.
"""

from __future__ import annotations

import argparse
import dataclasses
import functools
import math
import sys
from pathlib import Path

import numpy as np

from drake_ferl.cli import (
    TORQUE_SPEED_SERVO_HELP,
    UsageError,
    check_writable,
    describe,
    require_at_least,
    run_main,
    write_json,
)
from drake_ferl.config import EnvConfig, Scenario, SimConfig
from drake_ferl.diagram import FerlDiagram, build_closed_loop, set_initial_state
from drake_ferl.env import episode_pushes
from drake_ferl.evaluate import (
    EPISODE_KEYS,
    EvaluateConfig,
    evaluate_episodes,
    policies_under_test,
    with_pushes,
)
from drake_ferl.mujoco_model import DEFAULT_SUBSTEPS  # 0.05 ms: see the docstring
from drake_ferl.rewards import reads_effort
from drake_ferl.robot import TRUNK_BODY
from drake_ferl.rollout import EpisodeRules, EpisodeTally, episode_rules, judge_step, trunk_state
from drake_ferl.systems.capture_reference import CaptureStepMemory, CaptureStepReference
from drake_ferl.systems.servo_limit import speed_slope

ENGINES = ("mujoco",)


@dataclasses.dataclass
class StateMap:
    """Index maps between Drake's plant state [q; v] and MuJoCo's (qpos, qvel)."""

    drake_q_joint: np.ndarray  # Drake q indices of the 10 joints, in MuJoCo's joint order
    drake_v_joint: np.ndarray
    mj_q_joint: np.ndarray  # MuJoCo qpos indices of the same joints
    mj_v_joint: np.ndarray
    drake_q_base: slice  # [qw qx qy qz x y z]
    drake_v_base: slice  # [w_W; v_W]
    mj_q_base: int  # qpos address of the free joint: [x y z qw qx qy qz]
    mj_v_base: int  # qvel address: [v_W; w_body]

    @classmethod
    def build(cls, ferl: FerlDiagram, mj) -> StateMap:
        import mujoco

        plant, nq = ferl.plant, ferl.plant.num_positions()
        dq, dv, mq, mv = [], [], [], []
        for name in ferl.robot.joint_names:
            joint = plant.GetJointByName(name, ferl.model)
            index = mujoco.mj_name2id(mj, mujoco.mjtObj.mjOBJ_JOINT, name)
            dq.append(joint.position_start())
            dv.append(nq + joint.velocity_start())
            mq.append(mj.jnt_qposadr[index])
            mv.append(mj.jnt_dofadr[index])
        free = mujoco.mj_name2id(mj, mujoco.mjtObj.mjOBJ_JOINT, TRUNK_BODY)
        q_slice, v_slice = ferl.trunk_state_slices  # both index the full [q; v]
        return cls(np.array(dq), np.array(dv), np.array(mq), np.array(mv), q_slice, v_slice,
                   int(mj.jnt_qposadr[free]), int(mj.jnt_dofadr[free]))

    def to_mujoco(self, plant_state: np.ndarray, data) -> None:
        from pydrake.common.eigen_geometry import Quaternion
        from pydrake.math import RotationMatrix

        q = plant_state[self.drake_q_base]
        v = plant_state[self.drake_v_base]
        data.qpos[self.mj_q_base:self.mj_q_base + 3] = q[4:7]
        data.qpos[self.mj_q_base + 3:self.mj_q_base + 7] = q[:4]
        R_WB = RotationMatrix(Quaternion(q[:4] / np.linalg.norm(q[:4]))).matrix()
        data.qvel[self.mj_v_base:self.mj_v_base + 3] = v[3:6]
        data.qvel[self.mj_v_base + 3:self.mj_v_base + 6] = R_WB.T @ v[:3]
        data.qpos[self.mj_q_joint] = plant_state[self.drake_q_joint]
        data.qvel[self.mj_v_joint] = plant_state[self.drake_v_joint]

    def to_drake(self, data, size: int) -> np.ndarray:
        from pydrake.common.eigen_geometry import Quaternion
        from pydrake.math import RotationMatrix

        state = np.zeros(size)
        quaternion = np.array(data.qpos[self.mj_q_base + 3:self.mj_q_base + 7])
        state[self.drake_q_base] = np.concatenate(
            [quaternion, data.qpos[self.mj_q_base:self.mj_q_base + 3]])
        R_WB = RotationMatrix(Quaternion(quaternion / np.linalg.norm(quaternion))).matrix()
        omega_body = np.array(data.qvel[self.mj_v_base + 3:self.mj_v_base + 6])
        state[self.drake_v_base] = np.concatenate(
            [R_WB @ omega_body, data.qvel[self.mj_v_base:self.mj_v_base + 3]])
        state[self.drake_q_joint] = data.qpos[self.mj_q_joint]
        state[self.drake_v_joint] = data.qvel[self.mj_v_joint]
        return state




class MujocoEpisodes:
    """Episodes of one policy (or the reference alone) in MuJoCo, ``substeps`` MuJoCo steps
    per Drake plant step."""

    def __init__(self, scenario: Scenario, policy=None, include_phase: bool = False,
                 substeps: int = DEFAULT_SUBSTEPS) -> None:
        import mujoco

        from drake_ferl.mujoco_model import mjcf, servo_gains

        if substeps < 1:
            raise ValueError(f"substeps must be >= 1, got {substeps}")
        if scenario.control.capture_step.enabled and include_phase:
            raise UsageError("sim2sim does not model the capture-step reference's phase "
                             "observation (its gait clock); this policy observes it")
        self.scenario = scenario
        self.policy = policy
        self.include_phase = include_phase
        self.substeps = substeps
        # The Drake diagram supplies the initial state and the controller's parts, not the
        # simulation: its plant is never stepped here.
        self.ferl = build_closed_loop(scenario, None, include_pusher=False)
        self.context = self.ferl.diagram.CreateDefaultContext()
        self.model = mujoco.MjModel.from_xml_string(
            mjcf(scenario.sim.sdf_path, time_step=scenario.sim.time_step / substeps))
        self.data = mujoco.MjData(self.model)
        self.map = StateMap.build(self.ferl, self.model)
        gains = servo_gains(self.ferl.plant, self.ferl.model)
        order = [mujoco.mj_id2name(self.model, mujoco.mjtObj.mjOBJ_ACTUATOR, i)
                 for i in range(self.model.nu)]
        names = list(self.ferl.robot.joint_names)
        self.actuator_joint = np.array([names.index(n) for n in order])  # our joint per actuator
        self.kd_over_kp = np.array([gains[n].kd / gains[n].kp for n in order])
        # sim.servo_torque_speed: the servos held to their torque-speed line as
        # systems/servo_limit.py holds Drake's, at every MuJoCo step (MuJoCo's actuator force
        # is the PD at the step's own state: explicit, so no implicit damping in beta)
        self.servo_line = None
        if scenario.sim.servo_torque_speed:
            kp, kd, effort = (np.array([getattr(gains[n], k) for n in order])
                              for k in ("kp", "kd", "effort"))
            w0 = self.ferl.robot.velocity_limit[self.actuator_joint]
            self.servo_line = (kp, effort / kp, speed_slope(kp, kd, effort, w0, 0.0) / kp)
        joints = self.model.actuator_trnid[:, 0]
        self.actuator_qpos = self.model.jnt_qposadr[joints]
        self.actuator_dof = self.model.jnt_dofadr[joints]
        self.trunk = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, TRUNK_BODY)
        self.size = self.ferl.plant.num_positions() + self.ferl.plant.num_velocities()
        self.capture = (self.ferl.reference.control_update
                        if isinstance(self.ferl.reference, CaptureStepReference) else None)
        self.capture_memory = CaptureStepMemory.start()

    def _reference(self, t: float, plant_state: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
        """q_ref, v_ref of the control update at t (``plant_state``: the state it reads; None
        before the first update, which holds the gait's start as Drake's discrete state does).
        The capture-step reference runs the same update as Drake's (``CaptureStepUpdate``),
        carrying its memory through the episode; like Drake's, it reads the state of t + one
        plant step (measured: Drake's discrete plant steps before the reference's update)."""
        n = self.ferl.robot.num_joints
        if self.ferl.reference is None:
            return np.zeros(n), np.zeros(n)
        if self.capture is None or plant_state is None:
            q_ref, v_ref = self.ferl.gait.reference_and_rates(np.array([t]))
            return q_ref[0], v_ref[0]
        q_ref, v_ref, _, self.capture_memory = self.capture(t, plant_state, self.capture_memory)
        return q_ref, v_ref

    def _command(self, t: float, action: np.ndarray,
                 plant_state: np.ndarray | None = None) -> np.ndarray:
        """The servos' control (MuJoCo's actuator order) for q_cmd, v_cmd of the update at t."""
        q_ref, v_ref = self._reference(t, plant_state)
        q_cmd = self.ferl.adder.command(q_ref, action)
        i = self.actuator_joint
        return q_cmd[i] + self.kd_over_kp * v_ref[i]

    def _servo_control(self, ctrl: np.ndarray) -> np.ndarray:
        """The control sent now: ``ctrl``, or with the torque-speed servo its drive ctrl - q
        clipped as ``servo_limit.limited_command`` clips it, at the current q and v."""
        if self.servo_line is None:
            return ctrl
        _, limit, slope = self.servo_line
        q, v = self.data.qpos[self.actuator_qpos], self.data.qvel[self.actuator_dof]
        shift = slope * v
        return q + shift + np.clip(ctrl - q - shift, -limit, limit)

    def _step(self, ctrl: np.ndarray) -> None:
        """One Drake plant step of MuJoCo steps with the servos' control ``ctrl`` held (with
        the torque-speed servo, clipped again at each MuJoCo step)."""
        import mujoco

        if self.servo_line is None:
            self.data.ctrl[:] = ctrl
            mujoco.mj_step(self.model, self.data, nstep=self.substeps)
            return
        for _ in range(self.substeps):
            self.data.ctrl[:] = self._servo_control(ctrl)
            mujoco.mj_step(self.model, self.data)

    def _effort_fraction(self) -> np.ndarray:
        """``rollout.effort_fraction`` in MuJoCo: |actuator force| / effort limit, joint order."""
        fraction = np.empty(self.ferl.robot.num_joints)
        i = self.actuator_joint
        fraction[i] = np.abs(self.data.actuator_force) / self.ferl.robot.effort_limit[i]
        return fraction

    def _observe(self, t: float, plant_state: np.ndarray) -> np.ndarray:
        obs = self.ferl.observer.observe(plant_state)
        if self.include_phase:
            angle = 2.0 * math.pi * t / self.scenario.gait.period
            obs = np.concatenate([obs, [math.sin(angle), math.cos(angle)]])
        return obs

    def run(self, seconds: float, rng: np.random.Generator, pushes, rules: EpisodeRules,
            stop_on_fall: bool = True) -> dict:
        """One episode; returns evaluate's per-episode keys."""
        import mujoco

        set_initial_state(self.ferl, self.context, rng)
        plant_context = self.ferl.plant.GetMyContextFromRoot(self.context)
        state0 = self.ferl.plant.GetPositionsAndVelocities(plant_context)
        mujoco.mj_resetData(self.model, self.data)
        self.map.to_mujoco(state0, self.data)
        mujoco.mj_forward(self.model, self.data)
        h, period = self.scenario.sim.time_step, self.scenario.sim.control_period
        per_control = int(round(period / h))
        steps = int(round(seconds / period))
        n = self.ferl.robot.num_joints
        start = trunk_state(self.ferl, None, state0)
        self.capture_memory = CaptureStepMemory.start()
        ctrl = self._command(0.0, np.zeros(n))  # before the first update, as in Drake
        tally = EpisodeTally(start, rules, stop_on_fall)
        plant_state = state0
        for k in range(steps):
            t_k = k * period
            action = np.zeros(n)
            if self.policy is not None:
                action = np.clip(self.policy(self._observe(t_k, plant_state)), -1.0, 1.0)
            # the update at t_k; Drake's capture-step update reads the state that the plant
            # step from t_k ended in (the plant steps first), so it is made after that step
            new_ctrl = None if self.capture is not None else self._command(t_k, action)
            reading_effort = reads_effort(tally.step_rules.reward)
            effort = np.zeros(n) if reading_effort else None
            for j in range(per_control):
                t = t_k + j * h
                self.data.xfrc_applied[self.trunk, :] = 0.0
                for push in pushes:
                    if push.time <= t + 1e-12 < push.time + push.duration:
                        self.data.xfrc_applied[self.trunk, :3] += push.force
                self._step(ctrl)
                if reading_effort:  # the largest over the plant steps, as rollout's
                    effort = np.maximum(effort, self._effort_fraction())
                if j == 0:  # from the plant step after t_k on
                    ctrl = new_ctrl if new_ctrl is not None else self._command(
                        t_k, action, self.map.to_drake(self.data, self.size))
            plant_state = self.map.to_drake(self.data, self.size)
            outcome = judge_step(self.ferl, plant_state, tally.step_rules, steps - k - 1, effort,
                                 rules.pushed(pushes, t_k, t_k + period))
            if tally.add(outcome, (k + 1) * period):
                break
        t_end = tally.survival_time((k + 1) * period)
        distance = tally.distance_x()
        return {"survival_time": t_end, "fell": tally.fall_time is not None,
                "distance_x": distance, "lateral_drift": tally.lateral_drift(),
                "mean_vx": distance / t_end if t_end > 0 else 0.0,
                "return": tally.episode_return(), "reward_terms": tally.terms,
                "reached_goal": tally.reached_goal, "max_x": tally.max_x}


def mujoco_episodes(scenario: Scenario, env: EnvConfig, *, policy=None, include_phase=False,
                    episodes: int, seed: int, substeps: int = DEFAULT_SUBSTEPS) -> dict:
    """``evaluate_episodes`` in MuJoCo: the same seeds, pushes and summary keys."""
    runner = MujocoEpisodes(scenario, policy, include_phase, substeps)
    rules = episode_rules(env, scenario.sim)
    records = []
    for i in range(episodes):
        rng = np.random.default_rng(seed + i)
        pushes = episode_pushes(rng, env, scenario.gait.period)
        result = runner.run(env.episode_seconds, rng, pushes, rules)
        records.append({"seed": seed + i, **result, "pushes": len(pushes),
                        "impulse_total": float(sum(p.impulse for p in pushes))})
    mean = {k: float(np.mean([r[k] for r in records])) for k in EPISODE_KEYS}
    mean["survived_fraction"] = float(np.mean([not r["fell"] for r in records]))
    return {"episodes": records, "mean": mean,
            "settings": {"episodes": episodes, "seed": seed, "engine": "mujoco",
                         "mujoco_time_step": scenario.sim.time_step / substeps,
                         "episode_seconds": env.episode_seconds,
                         "perturbation": dataclasses.asdict(env.perturbation),
                         "weight": scenario.control.weight}}


def _parser() -> argparse.ArgumentParser:
    d = EvaluateConfig()
    p = argparse.ArgumentParser(prog="python -m drake_ferl.sim2sim", description=describe(__doc__))
    p.add_argument("run_dirs", type=Path, nargs="*", metavar="RUN_DIR",
                   help="run folders, or policies exported as FILE.onnx")
    p.add_argument("--reference-only", action="store_true", help="also the reference alone")
    p.add_argument("--gait", type=Path, metavar="FILE.yaml", help="with --reference-only: the gait")
    p.add_argument("--torque-speed-servo", action="store_true", help=TORQUE_SPEED_SERVO_HELP)
    p.add_argument("--engine", default="mujoco", help=f"the second simulator ({', '.join(ENGINES)})")
    p.add_argument("--episodes", type=int, default=d.episodes, help=f"default {d.episodes}")
    p.add_argument("--seed", type=int, default=d.seed, help=f"first episode's seed (default {d.seed})")
    p.add_argument("--perturb", action="store_true", help="the paper's pushes on")
    p.add_argument("--force-range", type=float, nargs=2, metavar=("MIN", "MAX"),
                   help="pushes of this range [N] (implies --perturb)")
    p.add_argument("--substeps", type=int, default=DEFAULT_SUBSTEPS,
                   help=f"MuJoCo steps per 5 ms plant step (default {DEFAULT_SUBSTEPS}: "
                        f"{1e3 * SimConfig().time_step / DEFAULT_SUBSTEPS:g} ms)")
    p.add_argument("--json", type=Path, required=True, help="both engines' episodes")
    return p


def _sim2sim(args: argparse.Namespace) -> int:
    if args.engine not in ENGINES:
        raise UsageError(f"--engine {args.engine}: unknown (known: {', '.join(ENGINES)})")
    require_at_least(args.episodes, 1, "--episodes")
    require_at_least(args.seed, 0, "--seed")
    require_at_least(args.substeps, 1, "--substeps")
    check_writable(args.json)
    policies = policies_under_test(args.run_dirs, reference_only=args.reference_only,
                                   gait=args.gait, torque_speed_servo=args.torque_speed_servo)
    out = {"policies": {}}
    print(f"{'policy':<28} {'engine':<7} {'stay up':>7} {'vx [m/s]':>9} {'drift [m]':>9}")
    for under_test in policies:
        env = with_pushes(under_test.env, args.perturb, args.force_range)
        rows = {}
        engines = (("drake", evaluate_episodes),
                   ("mujoco", functools.partial(mujoco_episodes, substeps=args.substeps)))
        for engine, run in engines:
            summary = run(under_test.scenario, env, policy=under_test.act,
                          include_phase=under_test.include_phase, episodes=args.episodes,
                          seed=args.seed)
            rows[engine] = summary
            m = summary["mean"]
            print(f"{under_test.label:<28} {engine:<7} "
                  f"{round(m['survived_fraction'] * args.episodes):>3}/{args.episodes:<3} "
                  f"{m['mean_vx']:>9.3f} {m['lateral_drift']:>9.3f}")
        out["policies"][under_test.label] = rows
    write_json(args.json, out)
    print(f"wrote {args.json}")
    return 0


def main(argv: list[str] | None = None) -> int:
    return run_main(_sim2sim, _parser(), argv)


if __name__ == "__main__":
    sys.exit(main())
