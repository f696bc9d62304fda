"""Run a built FERL diagram in Drake's Simulator, step by control step, and summarise it.

``play``, ``evaluate`` and the Monte Carlo analysis all roll out through here, and the
Gymnasium env uses the same fall test, so "fell" means one thing everywhere.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence

import numpy as np
from pydrake.common.eigen_geometry import Quaternion
from pydrake.math import RotationMatrix
from pydrake.systems.analysis import Simulator

from drake_ferl.config import EnvConfig, SimConfig
from drake_ferl.diagram import FerlDiagram, set_initial_state
from drake_ferl.orientation import roll_pitch_yaw
from drake_ferl.rewards import RewardFn, RewardState, add_terms, fall_charge, reads_effort
from drake_ferl.systems.pusher import Push
from drake_ferl.terrain import ground_height

BASE_POSE_COLUMNS = ("base_x", "base_y", "base_z", "base_qw", "base_qx", "base_qy", "base_qz")
BASE_VELOCITY_COLUMNS = ("base_vx", "base_vy", "base_vz")


@dataclasses.dataclass(frozen=True)
class TrunkState:
    """The trunk's pose and velocity in the world frame.

    Orientation is kept as the unit quaternion; the rotation matrix, tilt and roll-pitch-yaw
    are computed from it with scalar math (the env evaluates them at every control step, and a
    few scalar formulas cost less than building Drake rotation objects there).
    """

    position: np.ndarray  # (3,) trunk origin, m
    quaternion: np.ndarray  # (4,) [w, x, y, z], unit
    velocity: np.ndarray  # (3,) trunk origin velocity, m/s
    angular_velocity: np.ndarray  # (3,) rad/s

    @property
    def rotation(self) -> np.ndarray:
        """R_WT (3 x 3)."""
        return RotationMatrix(Quaternion(self.quaternion)).matrix()

    @property
    def tilt(self) -> float:
        """Angle between the trunk's z axis and world z (rad): R_WT[2, 2] = 1 - 2 (x^2 + y^2)."""
        _, x, y, _ = self.quaternion.tolist()
        return math.acos(min(1.0, max(-1.0, 1.0 - 2.0 * (x * x + y * y))))

    @property
    def roll_pitch_yaw(self) -> tuple[float, float, float]:
        """Drake's RollPitchYaw convention, R_WT = Rz(yaw) Ry(pitch) Rx(roll)."""
        return roll_pitch_yaw(self.quaternion)


def trunk_state(ferl: FerlDiagram, root_context,
                plant_state: np.ndarray | None = None) -> TrunkState:
    """The trunk's world pose and velocity, read from its floating-base state.

    The trunk is the robot's floating base, so its quaternion, origin position, angular and
    origin velocity (world frame) are entries of the plant state [q; v]: reading them costs no
    kinematics pass (EvalBodyPoseInWorld would recompute the whole tree after each step).
    Pass ``plant_state`` when it has been read already.
    """
    if plant_state is None:
        plant_state = ferl.plant.GetPositionsAndVelocities(
            ferl.plant.GetMyContextFromRoot(root_context))
    q_slice, v_slice = ferl.trunk_state_slices
    q, v = plant_state[q_slice], plant_state[v_slice]
    # Unit length, and w >= 0 (q and -q are the same rotation; as RotationMatrix.ToQuaternion).
    scale = math.copysign(1.0 / math.sqrt(q[:4] @ q[:4]), q[0])
    return TrunkState(q[4:7], q[:4] * scale, v[3:6], v[:3])


def trace_tilt(trace: dict[str, np.ndarray]) -> np.ndarray:
    """Trunk tilt (rad) at every row of a recorded trace, as ``TrunkState.tilt``."""
    qx, qy = trace["base_qx"], trace["base_qy"]
    return np.arccos(np.clip(1.0 - 2.0 * (qx * qx + qy * qy), -1.0, 1.0))


def reward_state(state: TrunkState, target_speed: float,
                 effort_fraction: np.ndarray | None = None, pushed: bool = False) -> RewardState:
    """What the rewards look at, from the trunk's state (and the servos' effort, for the
    rewards that read it; ``pushed``: see ``RewardState.pushed``)."""
    roll, pitch, yaw = state.roll_pitch_yaw
    return RewardState(roll=roll, pitch=pitch, yaw=yaw, velocity=state.velocity,
                       position=state.position, target_speed=target_speed,
                       effort_fraction=effort_fraction, pushed=pushed)


def effort_fraction(ferl: FerlDiagram, root_context) -> np.ndarray:
    """|joint torque| / effort limit of each servo (joint order) in the plant's last step:
    its net actuation, the PD servos' clamped output (or the torque-speed servo's). The
    discrete plant reports the actuation of its last update (zeros before the first)."""
    plant_context = ferl.plant.GetMyContextFromRoot(root_context)
    torque = ferl.plant.get_net_actuation_output_port().Eval(plant_context)
    return np.abs(torque) / ferl.robot.effort_limit


def is_fallen(ferl: FerlDiagram, state: TrunkState) -> bool:
    """Fallen: the trunk origin is below ``fall.min_height`` above the walking surface under
    it, or the trunk is tilted more than ``fall.max_tilt`` from upright."""
    fall = ferl.scenario.fall
    height = state.position[2] - float(ground_height(state.position[0], ferl.scenario.sim))
    return bool(height < fall.min_height or state.tilt > fall.max_tilt)


@dataclasses.dataclass(frozen=True)
class EpisodeRules:
    """How an episode is scored and when it ends early: a reward of Table III (or none) and
    the task's episode rules (``EnvConfig``: goal, fall charge)."""

    reward: RewardFn | None = None
    target_speed: float = 0.0  # m/s, the speed the reward asks for
    goal_x: float | None = None  # m, reaching it ends the episode (the stairs' top)
    charge_falls: bool = False  # a fall pays the living reward of the steps it cuts off
    fall_charge_cap: int | None = None  # ... of at most this many steps
    # s: a step that overlaps [push time, push time + this) is a pushed one
    # (``RewardState.pushed``; the servo_effort reward does not charge it)
    saturation_grace: float = 0.0

    def pushed(self, pushes: Sequence[Push], t0: float, t1: float) -> bool:
        """Whether the control step [t0, t1) overlaps [push time, push time +
        ``saturation_grace``) of one of ``pushes`` (never with a grace of 0)."""
        grace = self.saturation_grace
        return grace > 0 and any(p.time < t1 and t0 < p.time + grace for p in pushes)


UNSCORED = EpisodeRules()


def episode_rules(env: EnvConfig, sim: SimConfig) -> EpisodeRules:
    """The rules of ``env``'s episodes on ``sim``'s terrain, as the Gymnasium env plays them."""
    from drake_ferl.rewards import reward_function

    return EpisodeRules(reward_function(env.reward, env.task, env.saturation_cost),
                        env.target_speed, env.goal_x(sim),
                        env.charge_falls, env.fall_charge_cap, env.saturation_grace)


@dataclasses.dataclass(frozen=True)
class StepOutcome:
    """What one control step did: the state it ended in, its reward terms, fall and goal."""

    state: TrunkState
    plant_state: np.ndarray | None  # [q; v] after the step (None after a simulator error)
    terms: dict[str, float]
    fell: bool
    reached_goal: bool
    simulator_error: str | None = None  # the step could not be simulated (nothing else holds)


def simulator_error_text(error: RuntimeError) -> str:
    """The first line of a simulator error (Drake's can run to pages)."""
    return str(error).splitlines()[0] if str(error) else repr(error)


def episode_step(ferl: FerlDiagram, simulator: Simulator, t_next: float, rules: EpisodeRules,
                 steps_left: int, pushed: bool = False) -> StepOutcome:
    """Advance ``simulator`` to ``t_next`` and judge the step: the one episode step of the
    Gymnasium env, of every rollout and of gait_quality's recording.

    ``steps_left``: the episode's steps after this one (what a fall charges, with
    ``rules.charge_falls``). ``pushed``: a push acted near this step (``RewardState.pushed``).
    A simulator error (say the contact solver failing to converge) is returned, not raised;
    every caller ends its episode there.
    """
    context = simulator.get_mutable_context()
    effort = None
    try:
        if reads_effort(rules.reward):
            effort = advance_reading_effort(ferl, simulator, t_next)
        else:
            simulator.AdvanceTo(t_next)
    except RuntimeError as error:
        return StepOutcome(trunk_state(ferl, context), None, {}, False, False,
                           simulator_error_text(error))
    plant_state = ferl.plant.GetPositionsAndVelocities(ferl.plant.GetMyContextFromRoot(context))
    return judge_step(ferl, plant_state, rules, steps_left, effort, pushed)


def advance_reading_effort(ferl: FerlDiagram, simulator: Simulator, t_next: float) -> np.ndarray:
    """Advance to ``t_next`` one plant step at a time (the same discrete updates as one
    AdvanceTo) and return each servo's largest ``effort_fraction`` over those steps. The
    servos saturate mostly in the plant step after a new command (the command steps at the
    control rate), so the control step's last plant step alone misses most of it."""
    context = simulator.get_context()
    h = ferl.scenario.sim.time_step
    t_start = context.get_time()
    steps = max(1, int(round((t_next - t_start) / h)))
    largest = np.zeros(ferl.robot.num_joints)
    for k in range(1, steps + 1):
        simulator.AdvanceTo(t_next if k == steps else t_start + k * h)
        largest = np.maximum(largest, effort_fraction(ferl, context))
    return largest


def judge_step(ferl: FerlDiagram, plant_state: np.ndarray, rules: EpisodeRules,
               steps_left: int, effort: np.ndarray | None = None,
               pushed: bool = False) -> StepOutcome:
    """The reward terms, fall (with its charge) and goal of a step that ended in
    ``plant_state`` ([q; v] in the plant's order), whichever engine simulated it.
    ``effort``: each servo's largest ``effort_fraction`` over the step's plant steps, for
    the rewards that read it; ``pushed``: ``RewardState.pushed``."""
    state = trunk_state(ferl, None, plant_state)
    terms = ({} if rules.reward is None
             else rules.reward(reward_state(state, rules.target_speed, effort, pushed)))
    fell = is_fallen(ferl, state)
    if fell and rules.reward is not None and rules.charge_falls:
        terms.update(fall_charge(terms, steps_left, rules.fall_charge_cap))
    reached_goal = (not fell and rules.goal_x is not None
                    and float(state.position[0]) >= rules.goal_x)
    return StepOutcome(state, plant_state, terms, fell, reached_goal)


@dataclasses.dataclass
class EpisodeTally:
    """One episode's running account, step by step, whichever engine simulates it (``Rollout``
    here, MuJoCo in ``sim2sim``): the reward terms up to and including the step that falls,
    the fall, the furthest trunk x before it, and the goal."""

    start: TrunkState
    rules: EpisodeRules
    stop_on_fall: bool
    terms: dict[str, float] = dataclasses.field(default_factory=dict)
    fall_time: float | None = None
    at_fall: TrunkState | None = None
    last: TrunkState | None = None  # the state after the last step taken in
    max_x: float = math.nan
    reached_goal: bool = False

    def __post_init__(self) -> None:
        self.last = self.start
        self.max_x = float(self.start.position[0])

    @property
    def step_rules(self) -> EpisodeRules:
        """The rules of the next step: after a fall, none (the episode is scored up to it)."""
        return self.rules if self.fall_time is None else UNSCORED

    def add(self, outcome: StepOutcome, t: float) -> bool:
        """Take in a step that ended at time ``t``; True when the episode ends with it."""
        self.last = outcome.state
        if self.fall_time is not None:
            return False
        add_terms(self.terms, outcome.terms)
        if outcome.fell:
            self.fall_time, self.at_fall = t, outcome.state
            return self.stop_on_fall
        self.max_x = max(self.max_x, float(outcome.state.position[0]))
        if outcome.reached_goal:
            self.reached_goal = True
            return True
        return False

    def end_state(self) -> TrunkState:
        """Where distances are measured to: the fall, or the last step."""
        return self.at_fall or self.last

    def survival_time(self, now: float) -> float:
        return self.fall_time if self.fall_time is not None else now

    def distance_x(self) -> float:
        return float(self.end_state().position[0] - self.start.position[0])

    def lateral_drift(self) -> float:
        return float(abs(self.end_state().position[1] - self.start.position[1]))

    def episode_return(self) -> float:
        return float(sum(self.terms.values()))


@dataclasses.dataclass
class RolloutResult:
    """What one rollout did. Distances are measured up to the fall, or to the end."""

    seconds_simulated: float
    fell: bool
    fall_time: float | None
    distance_x: float
    lateral_drift: float
    mean_vx: float
    final_height: float
    max_x: float = 0.0  # furthest trunk x up to the fall (or the end)
    reached_goal: bool = False  # stopped at goal_x (the stairs' top) before any fall
    episode_return: float = 0.0  # sum of the step rewards (when a reward was given)
    reward_terms: dict[str, float] = dataclasses.field(default_factory=dict)  # sums per term
    trace: dict[str, np.ndarray] | None = None
    simulator_error: str | None = None  # the rollout ended at a step that could not be simulated

    def summary(self) -> dict:
        return {k: v for k, v in dataclasses.asdict(self).items()
                if k != "trace" and not (k == "simulator_error" and v is None)}


class Rollout:
    """A simulator over one FERL diagram, reusable across episodes."""

    def __init__(self, ferl: FerlDiagram) -> None:
        self.ferl = ferl
        self.simulator = Simulator(ferl.diagram)
        self.context = self.simulator.get_mutable_context()
        self._pushes: tuple[Push, ...] = ()  # the episode's, set by reset

    def reset(self, rng: np.random.Generator | None = None,
              pushes: Sequence[Push] = ()) -> None:
        self.context.SetTime(0.0)
        self.ferl.diagram.SetDefaultContext(self.context)
        set_initial_state(self.ferl, self.context, rng)
        pusher = self.ferl.pusher
        if pusher is not None:
            pusher.set_schedule(pusher.GetMyMutableContextFromRoot(self.context), pushes)
        elif pushes:
            raise ValueError("this diagram was built without a Pusher (include_pusher=False)")
        self._pushes = tuple(pushes)  # for the rules' saturation grace
        self.simulator.Initialize()

    def run(self, seconds: float, *, record: bool = False, stop_on_fall: bool = False,
            rules: EpisodeRules = UNSCORED) -> RolloutResult:
        """Simulate from the current (reset) state for ``seconds``, control step by control
        step (``episode_step``, as the env steps); with ``rules.reward``, sum the step rewards
        as the env would (up to and including the step that falls, with the env's ``fall``
        term when ``rules.charge_falls``). With ``rules.goal_x``, stop when the trunk gets
        there before any fall, as the env's episode does. A simulator error ends the rollout
        (``RolloutResult.simulator_error``)."""
        ferl = self.ferl
        period = ferl.scenario.sim.control_period
        steps = int(round(seconds / period))
        rows: list[np.ndarray] = []
        tally = EpisodeTally(trunk_state(ferl, self.context), rules, stop_on_fall)
        if record:
            rows.append(self._row(tally.start))
        error = None
        for k in range(1, steps + 1):
            pushed = rules.pushed(self._pushes, (k - 1) * period, k * period)
            outcome = episode_step(ferl, self.simulator, k * period, tally.step_rules, steps - k,
                                   pushed)
            if outcome.simulator_error is not None:
                error = outcome.simulator_error
                tally.last = outcome.state  # the state the failed step was left in
                break
            if record:
                rows.append(self._row(outcome.state))
            if tally.add(outcome, k * period):
                break
        t_end = tally.survival_time(self.context.get_time())
        distance = tally.distance_x()
        trace = None
        if record:
            table = np.array(rows)
            trace = dict(zip(self.trace_columns(), table.T, strict=True))
        return RolloutResult(
            seconds_simulated=float(self.context.get_time()),
            fell=tally.fall_time is not None,
            fall_time=tally.fall_time,
            distance_x=distance,
            lateral_drift=tally.lateral_drift(),
            mean_vx=distance / t_end if t_end > 0 else 0.0,
            final_height=float(tally.last.position[2]),
            max_x=tally.max_x,
            reached_goal=tally.reached_goal,
            episode_return=tally.episode_return(),
            reward_terms=tally.terms,
            trace=trace,
            simulator_error=error)

    def trace_columns(self) -> list[str]:
        names = self.ferl.robot.joint_names
        return (["time"] + [f"ref_{n}" for n in names] + [f"cmd_{n}" for n in names]
                + [f"q_{n}" for n in names] + list(BASE_POSE_COLUMNS)
                + list(BASE_VELOCITY_COLUMNS))

    def _row(self, state: TrunkState) -> np.ndarray:
        ferl, context = self.ferl, self.context
        n = ferl.robot.num_joints
        if ferl.reference is not None:
            q_ref = ferl.reference.q_ref_port.Eval(ferl.reference.GetMyContextFromRoot(context))
        else:
            q_ref = np.full(n, np.nan)
        desired = ferl.adder.desired_state_port.Eval(ferl.adder.GetMyContextFromRoot(context))
        q = ferl.observer.observe(
            ferl.plant.get_state_output_port().Eval(ferl.plant.GetMyContextFromRoot(context)))
        return np.concatenate([[context.get_time()], q_ref, desired[:n], q[:n], state.position,
                               state.quaternion, state.velocity])
