"""The configs of the simulation and of training, as plain dataclasses with one default each.

This module holds what a scenario and a training run are made of (``Scenario``: robot, gait,
control, fall rule; ``EnvConfig``; ``PPOConfig``; ``TrainConfig``) and the YAML plumbing. It
does not hold every tunable: a command's own settings live beside the command
(``EvaluateConfig`` in evaluate, ``SweepConfig`` in sweep.grid, ``MonteCarloConfig`` in
montecarlo.settings, ``PlayConfig``, ``PromoteConfig``, ``BenchConfig``, ...), each a frozen
dataclass loaded the same way.

Configs load from YAML (``config_io.load_config``) and are validated on creation, so that a bad value
is reported by name before any simulation starts. They are frozen: ``with_overrides`` (or
``dataclasses.replace``) returns a changed copy, validated again.

Coordinates: Drake is z-up with x forward and y left. The paper's Table III writes heights as
p_y because Unity is y-up; here "height" is always world z and "forward" world x.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import TYPE_CHECKING

from drake_ferl.config_io import ConfigError
from drake_ferl.config_io import require as _require

if TYPE_CHECKING:
    import numpy as np

PACKAGE_ROOT = Path(__file__).resolve().parent.parent


def _model_dir() -> Path:
    """The robot and terrain models: ``drake_ferl/sdf/`` in an installed wheel (pyproject maps
    the top-level ``sdf/`` there), ``sdf/`` beside the package in a checkout."""
    for folder in (Path(__file__).resolve().parent / "sdf", PACKAGE_ROOT / "sdf"):
        if (folder / "khr3hv.sdf").is_file():
            return folder
    raise FileNotFoundError(f"no khr3hv.sdf in {Path(__file__).resolve().parent / 'sdf'} "
                            f"or {PACKAGE_ROOT / 'sdf'}: a broken install")


MODEL_DIR = _model_dir()
DEFAULT_SDF_NAME = "khr3hv.sdf"
DEFAULT_SDF = MODEL_DIR / DEFAULT_SDF_NAME
GROUND_SDF = MODEL_DIR / "ground.sdf"


def resolve_sdf(value: str) -> Path:
    """The robot model that ``SimConfig.sdf`` names: a file name in the package's model folder
    (the default, ``khr3hv.sdf``), or a path to a file of one's own. A path that does not exist
    here but names one of the package's models (an old run folder records the absolute path of
    the machine that trained it) falls back to the package's model, with a warning."""
    path = Path(value)
    if path.name == str(value) and (MODEL_DIR / path.name).is_file():
        return MODEL_DIR / path.name
    if path.is_file():
        return path
    if (MODEL_DIR / path.name).is_file():
        import warnings

        warnings.warn(f"robot model {value} does not exist here; using the package's "
                      f"{MODEL_DIR / path.name}", stacklevel=2)
        return MODEL_DIR / path.name
    raise ConfigError(f"sim.sdf: robot model {value} does not exist")


SWING_SPACES = ("cartesian", "joint")  # GaitConfig.swing_space
TRUNK_PLANS = ("sinusoid", "zmp")  # GaitConfig.trunk_plan
ZMP_CYCLES = ("harmonics", "exact")  # GaitConfig.zmp_cycle
NOMINAL_VELOCITIES = ("walk", "plan")  # CaptureStepConfig.nominal_velocity


@dataclasses.dataclass(frozen=True)
class GaitConfig:
    """The sinusoidal reference gait of the paper's section II-C.

    One gait cycle (``period``) holds four phases: double support with the trunk swaying over
    the left foot, left single support while the right foot swings forward, and the mirror
    image of both. ``step_length`` is how far one foot travels relative to the trunk in one
    single-support phase, so the nominal walking speed is ``2 * step_length / period``.
    """

    # The defaults pass every check of ``python -m drake_ferl.feasibility`` (joint rates under
    # the servo's 7.48 rad/s, ZMP inside the stance sole, torques, contact, walks alone 25 s
    # from 5 seeds): found by screening 2000 random gaits of a box with the six nominal checks
    # and then the simulated one (analysis/gait_default/README.md). The hand-set gait they
    # replace is configs/gait_hand.yaml.
    period: float = 0.69  # s, whole two-step cycle
    step_length: float = 0.047  # m, fore-aft travel of each foot per step (nominal 0.136 m/s)
    step_height: float = 0.016  # m, peak lift of the swing foot's ankle
    stance_width: float = 0.0102  # m, lateral distance of each ankle-roll axis from the mid-plane
    stance_height: float = 0.205  # m, height of the hip-roll axes above the soles (crouch)
    stance_x: float = 0.0055  # m, fore-aft offset of both ankles from the hip axes (+ = forward)
    sway_amplitude: float = 0.015  # m, lateral trunk sway over the support foot
    double_support_ratio: float = 0.31  # fraction of each half cycle with both feet down
    sway_phase: float = 0.45  # rad, phase lag of the sway; 0 peaks it a quarter cycle after touchdown
    ramp_time: float = 0.69  # s, smooth start: step length and sway grow from 0 over this time
    # How the trunk moves over the feet. "sinusoid" (the paper's): it sways on a sinusoid of
    # sway_amplitude and sway_phase and advances steadily. "zmp" (a variant, beyond the
    # paper): Drake's ZmpPlanner moves it (sideways and fore-aft) so that the cart-table ZMP
    # follows the support sole (drake_ferl/zmp_plan.py); sway_amplitude and sway_phase are
    # then unused. Either way the reference stays a function of time.
    trunk_plan: str = "sinusoid"
    # With trunk_plan "zmp": how many times the plan is corrected by the multibody ZMP (a
    # variant, beyond the paper; Kajita et al.'s two-stage preview in spirit). Each pass
    # poses the planned cycle as the feasibility pass does, takes how far the whole-body ZMP
    # lies from the plan's point-mass one (the swing leg's momentum), and plans again with the
    # desired ZMP moved the other way by that gap (a fixed-point iteration: summing the gaps
    # overshot). 0: the point-mass plan alone; 2 settle within a millimetre (tests/test_zmp_plan.py).
    zmp_corrections: int = 0
    # With trunk_plan "zmp": how the repeated cycle of the plan is represented. "harmonics"
    # (the default): the first ten harmonics of the preview plan's cycle, smooth, so a desired
    # ZMP that jumps from sole to sole (no double support) is missed by centimetres around each
    # touchdown. "exact" (a variant): the periodic solution of the cart-table equation for the
    # cycle's desired ZMP, solved on a 0.5 ms grid, whose centre-of-mass acceleration steps
    # where the desired ZMP does (drake_ferl/zmp_plan.py, analysis/gait_walk_0.3/exact_cycle/).
    zmp_cycle: str = "harmonics"
    # How the swing foot travels forward. None (the default): a cubic Hermite in the trunk
    # frame, so the foot's world velocity is a smoothstep's, peaking at 1.5 times its mean. A
    # fraction r in (0, 0.5] (a variant, beyond the paper, ``gait.cruise_progress``): the world
    # velocity rises on a half-cosine over the first r of the swing, cruises, and falls over
    # the last r, peaking at 1 / (1 - r) times its mean; the same step at lower peak joint
    # rates, for larger accelerations near lift-off and touchdown.
    swing_ramp: float | None = None
    # What the swing leg interpolates. "cartesian" (the paper's): the ankle target's path
    # above, through the IK at every instant. "joint" (a variant, beyond the paper,
    # ``SinusoidalGait.joint_reference``): the swing leg's joints move on a cubic Hermite
    # from the lift-off pose to the touchdown pose (the stance's joint rates at both ends),
    # plus the lift as a joint-space bump; the foot stays level (the pitch joints' sum is
    # linear in the joints) and the peak joint rates fall (analysis/gait_walk_0.3/joint_swing/).
    # The feasibility pass checks the swing sole's clearance, which this path does not keep.
    swing_space: str = "cartesian"

    def __post_init__(self) -> None:
        _require(self.period > 0, f"gait.period must be > 0 s, got {self.period}")
        _require(self.step_length >= 0, f"gait.step_length must be >= 0 m, got {self.step_length}")
        _require(self.step_height >= 0, f"gait.step_height must be >= 0 m, got {self.step_height}")
        _require(self.stance_height > 0,
                 f"gait.stance_height must be > 0 m, got {self.stance_height}")
        _require(self.stance_width >= 0, f"gait.stance_width must be >= 0 m, got {self.stance_width}")
        _require(self.sway_amplitude >= 0,
                 f"gait.sway_amplitude must be >= 0 m, got {self.sway_amplitude}")
        _require(0 <= self.double_support_ratio < 1,
                 f"gait.double_support_ratio must be in [0, 1), got {self.double_support_ratio}")
        _require(self.ramp_time >= 0, f"gait.ramp_time must be >= 0 s, got {self.ramp_time}")
        _require(self.trunk_plan in TRUNK_PLANS, f"unknown gait.trunk_plan {self.trunk_plan!r} "
                 f"(known: {', '.join(TRUNK_PLANS)})")
        _require(self.zmp_corrections >= 0,
                 f"gait.zmp_corrections must be >= 0, got {self.zmp_corrections}")
        _require(self.zmp_corrections == 0 or self.trunk_plan == "zmp",
                 f"gait.zmp_corrections ({self.zmp_corrections}) corrects a ZMP plan: it needs "
                 f"gait.trunk_plan zmp, got {self.trunk_plan!r}")
        _require(self.zmp_cycle in ZMP_CYCLES, f"unknown gait.zmp_cycle {self.zmp_cycle!r} "
                 f"(known: {', '.join(ZMP_CYCLES)})")
        _require(self.zmp_cycle == "harmonics" or self.trunk_plan == "zmp",
                 f"gait.zmp_cycle {self.zmp_cycle!r} shapes a ZMP plan: it needs "
                 f"gait.trunk_plan zmp, got {self.trunk_plan!r}")
        _require(self.swing_ramp is None or 0 < self.swing_ramp <= 0.5,
                 f"gait.swing_ramp must be null or in (0, 0.5], got {self.swing_ramp}")
        _require(self.swing_space in SWING_SPACES, f"unknown gait.swing_space "
                 f"{self.swing_space!r} (known: {', '.join(SWING_SPACES)})")

    @property
    def nominal_speed(self) -> float:
        """Forward speed of the trunk if the stance foot never slips (m/s)."""
        return 2.0 * self.step_length / self.period

    @property
    def single_support_time(self) -> float:
        """How long each foot swings (s): the single support of the other leg."""
        return (1.0 - self.double_support_ratio) * 0.5 * self.period

    @property
    def double_support_time(self) -> float:
        """How long both feet stand after each touchdown (s)."""
        return self.double_support_ratio * 0.5 * self.period

    @property
    def stance_time(self) -> float:
        """How long each foot stands per cycle (s), from its touchdown to its lift-off."""
        return self.period - self.single_support_time

    @property
    def touchdown_reach(self) -> float:
        """How far ahead of its mid-stance a foot lands (m): half the distance the trunk
        covers at the nominal speed while the foot stands."""
        return 0.5 * self.nominal_speed * self.stance_time


STAIRS_DIRECTIONS = ("up", "down")  # StairsConfig.direction


@dataclasses.dataclass(frozen=True)
class StairsConfig:
    """A straight flight of stairs along +x, generated as SDF (see ``terrain.py``)."""

    rise: float = 0.015  # m, height of each step
    run: float = 0.14  # m, depth of each step (longer than the 95 mm sole)
    count: int = 5  # number of steps (risers); a landing follows the last one
    start_x: float = 0.25  # m, world x of the first riser
    width: float = 0.6  # m
    # "up" (the task's): from the ground up to a landing. "down": the same flight mirrored in
    # height, from a platform count * rise high down to the ground (the robot starts on it).
    direction: str = "up"

    def __post_init__(self) -> None:
        _require(self.direction in STAIRS_DIRECTIONS, f"unknown stairs.direction "
                 f"{self.direction!r} (known: {', '.join(STAIRS_DIRECTIONS)})")
        _require(self.rise > 0, f"stairs.rise must be > 0 m, got {self.rise}")
        _require(self.run > 0, f"stairs.run must be > 0 m, got {self.run}")
        _require(self.count >= 1, f"stairs.count must be >= 1, got {self.count}")
        _require(self.width > 0, f"stairs.width must be > 0 m, got {self.width}")

    @property
    def top_height(self) -> float:
        """Height of the highest tread (the landing going up, the start platform going down)."""
        return self.rise * self.count

    def height_of_tread(self, tread: int | np.ndarray) -> float | np.ndarray:
        """Height of tread ``tread`` (0: before the first riser, ``count``: past the last)."""
        return (tread if self.direction == "up" else self.count - tread) * self.rise

    @property
    def landing_x(self) -> float:
        """World x of the top riser: the landing starts here."""
        return self.start_x + self.count * self.run

    @property
    def success_x(self) -> float:
        """The stairs are climbed when the trunk gets half a step's run over the landing."""
        return self.landing_x + 0.5 * self.run


@dataclasses.dataclass(frozen=True)
class SimConfig:
    """The plant, its contact model and the control rate."""

    time_step: float = 0.005  # s, plant step: the paper's fixed physics step
    control_period: float = 0.02  # s, the reference and the policy update at this rate
    contact_approximation: str = "lagged"  # SAP variant: lagged, similar or sap
    terrain: str = "flat"  # flat or stairs
    stairs: StairsConfig = dataclasses.field(default_factory=StairsConfig)
    sdf: str = DEFAULT_SDF_NAME  # robot model: a file in the package's sdf/, or a path
    # The servo model. False (the paper's, Unity's and the default): Drake's joint PD with an
    # effort limit, which caps torque but not speed. True (a variant): the same PD held to a
    # DC servo's torque-speed line, the driving torque falling to zero at the SDF's velocity
    # limit (the servo's no-load 7.48 rad/s), systems/servo_limit.py.
    servo_torque_speed: bool = False

    @property
    def sdf_path(self) -> Path:
        """The robot model file (see ``resolve_sdf``)."""
        return resolve_sdf(self.sdf)

    def __post_init__(self) -> None:
        _require(self.time_step > 0, f"sim.time_step must be > 0 s, got {self.time_step}")
        _require(self.control_period >= self.time_step,
                 f"sim.control_period ({self.control_period}) must be >= sim.time_step "
                 f"({self.time_step})")
        ratio = self.control_period / self.time_step
        _require(abs(ratio - round(ratio)) < 1e-6,
                 f"sim.control_period ({self.control_period}) must be a whole multiple of "
                 f"sim.time_step ({self.time_step})")
        _require(self.contact_approximation in ("lagged", "similar", "sap"),
                 f"sim.contact_approximation must be lagged, similar or sap, got "
                 f"{self.contact_approximation!r}")
        _require(self.terrain in ("flat", "stairs"),
                 f"sim.terrain must be flat or stairs, got {self.terrain!r}")


@dataclasses.dataclass(frozen=True)
class CaptureStepConfig:
    """A variant beyond the paper: the reference moves each swing foot's landing point by the
    capture-point offset of the measured trunk velocity (``drake_ferl.capture_step``).

    The paper's reference is a function of time alone; this one feeds back the trunk's
    velocity error e (measured minus the gait's own) and lands the swing foot
    ``gain * e / omega`` further along it (omega = sqrt(g / z_com), the linear inverted
    pendulum's), within the bounds below. Off by default."""

    enabled: bool = False
    gain: float = 1.0  # fraction of the capture-point offset e / omega the foothold moves
    max_forward: float = 0.02  # m, bound on the fore-aft foothold shift (either way)
    # m, bound on the backward shift instead, when set: a walker pushed backward must step
    # back against its own stride, the forward one only lengthen it
    max_backward: float | None = None
    max_sideways: float = 0.015  # m, bound on the outward sideways shift (never inward)
    # Step timing: the gait's clock runs at 1 + min(timing_gain * max(|e| - timing_deadband,
    # 0), max_speedup) times real time (|e| in m/s), so a pushed robot steps sooner as well as
    # further. 0: the paper's timing (the clock is the simulation's). Undisturbed, |e| stays
    # up to about 0.1 m/s (the fit of the gait's own velocity is not exact), hence the band.
    timing_gain: float = 0.0  # per m/s
    timing_deadband: float = 0.1  # m/s
    max_speedup: float = 0.5
    # A backward error e_x < -timing_deadband slows the clock instead, to 1 - min(reverse_gain
    # * (-e_x - timing_deadband), max_reverse) times real time; below 0 the gait plays
    # backward and steps back. 0: off (a backward error speeds the clock up like any other).
    reverse_gain: float = 0.0  # per m/s
    max_reverse: float = 2.0
    # The velocity error's zero: "walk" (the default), the trunk's velocity over the cycle of
    # the reference walking alone (``diagram.undisturbed_trunk_velocity``), so the gait must
    # walk alone; "plan", the velocity of its posed cycle (a level trunk over still stance
    # feet, as the feasibility pass poses it: ``capture_step.planned_trunk_velocity``), so a
    # planned gait that falls alone can be given the feedback. The paper's sinusoidal trunk
    # walks up to 0.19 m/s sideways off its plan, so "plan" suits the ZMP plan
    # (analysis/gait_walk_0.3/exact_cycle/).
    nominal_velocity: str = "walk"
    # The swing foot's height held against the trunk's roll: its ankle target is raised in
    # the trunk frame to the height of the plan's target rotated back by roll_lift_gain times
    # the trunk's measured roll, so a trunk that rolls toward the swing side does not lower
    # the foot onto the ground before its touchdown (capture_step.CaptureStepper.roll_lift;
    # analysis/gait_walk_0.3/exact_cycle/roll_lift/). The raise grows over the swing's first
    # part and fades over the stance's first roll_lift_hold seconds. 0: off.
    roll_lift_gain: float = 0.0
    roll_lift_hold: float = 0.15  # s

    def __post_init__(self) -> None:
        _require(self.gain >= 0, f"control.capture_step.gain must be >= 0, got {self.gain}")
        _require(self.roll_lift_gain >= 0, f"control.capture_step.roll_lift_gain must be >= 0, "
                 f"got {self.roll_lift_gain}")
        _require(self.roll_lift_hold > 0, f"control.capture_step.roll_lift_hold must be > 0 s, "
                 f"got {self.roll_lift_hold}")
        _require(self.timing_gain >= 0,
                 f"control.capture_step.timing_gain must be >= 0 per m/s, got {self.timing_gain}")
        _require(self.timing_deadband >= 0, f"control.capture_step.timing_deadband must be "
                 f">= 0 m/s, got {self.timing_deadband}")
        _require(self.max_speedup >= 0,
                 f"control.capture_step.max_speedup must be >= 0, got {self.max_speedup}")
        _require(self.reverse_gain >= 0, f"control.capture_step.reverse_gain must be >= 0 "
                 f"per m/s, got {self.reverse_gain}")
        _require(self.max_reverse >= 0,
                 f"control.capture_step.max_reverse must be >= 0, got {self.max_reverse}")
        _require(self.nominal_velocity in NOMINAL_VELOCITIES,
                 f"unknown control.capture_step.nominal_velocity {self.nominal_velocity!r} "
                 f"(known: {', '.join(NOMINAL_VELOCITIES)})")
        _require(self.max_forward >= 0,
                 f"control.capture_step.max_forward must be >= 0 m, got {self.max_forward}")
        _require(self.max_backward is None or self.max_backward >= 0,
                 f"control.capture_step.max_backward must be >= 0 m, got {self.max_backward}")
        _require(self.max_sideways >= 0,
                 f"control.capture_step.max_sideways must be >= 0 m, got {self.max_sideways}")

    @property
    def backward_bound(self) -> float:
        """The bound on the backward foothold shift (m): ``max_backward``, else ``max_forward``."""
        return self.max_forward if self.max_backward is None else self.max_backward


@dataclasses.dataclass(frozen=True)
class StairsPlanConfig:
    """A variant of the reference for the stairs task: each foot's target height follows the
    flight's known geometry as a function of time (``drake_ferl.stairs_plan``); still
    feedforward. Off by default (the paper's reference keeps the feet level)."""

    enabled: bool = False
    speed_ratio: float = 1.0  # the plan's trunk advances at this fraction of the nominal speed
    # The foothold variant (issue 19; all off by default, which is the plan above):
    x_offset: float = 0.0  # m, added to the plan's trunk x (the measured start-up lag)
    footholds: bool = False  # shift each touchdown so the whole sole lands on one tread
    edge_margin: float = 0.01  # m, kept between a sole and the riser edges by those shifts
    per_tread: int = 0  # 0: each touchdown shifted least; n >= 2: n touchdowns per tread, spread
    # evenly over the free part of each tread (a fixed cadence, the same on every step)
    rise_fraction: float = 1.0  # share of a swing over which the foot changes tread height
    edge_lift: float = 0.0  # m, extra lift of a rising swing (flat-topped, so it lasts
    # until late in the swing, when the heel passes over the edge)
    soft_landing: bool = False  # the edge lift's bump squared, so the foot lands with no
    # vertical speed; the bump 1 - (2s - 1)^4 alone (False) sets it down at
    # 8 edge_lift / single-support time (0.24 m/s on the stairs reference), an impact
    shift_delay: float = 0.0  # share of a swing before its foothold shift starts (so a foot
    # lifts before it reaches for a far tread)
    flight_crouch: float = 0.0  # m, the trunk lowers this much over the cycle before the
    # first touchdown the flight changes (more reach for the long steps between treads)
    trunk_spline: bool = False  # the trunk's shift through its knots (midway at each
    # touchdown, over the stance foot after the double support) as a C1 spline that keeps
    # moving through them, instead of stopping at each (smoothstep)
    transfer: float = 0.0  # share of the way from between the feet to over the new stance
    # foot that the trunk's shift moves in each double support (0: it stays between the feet)
    trunk_share: float = 0.5  # the trunk plan's height: the lower foot's plus this share of
    # the difference to the higher (0.5: their mean, as above; 0: the lower leg keeps its length)

    def __post_init__(self) -> None:
        _require(self.speed_ratio > 0,
                 f"control.stairs_plan.speed_ratio must be > 0, got {self.speed_ratio}")
        _require(self.edge_margin >= 0,
                 f"control.stairs_plan.edge_margin must be >= 0 m, got {self.edge_margin}")
        _require(self.per_tread == 0 or self.per_tread >= 2,
                 f"control.stairs_plan.per_tread must be 0 or >= 2, got {self.per_tread}")
        _require(0 <= self.shift_delay < 1,
                 f"control.stairs_plan.shift_delay must be in [0, 1), got {self.shift_delay}")
        _require(self.flight_crouch >= 0,
                 f"control.stairs_plan.flight_crouch must be >= 0 m, got {self.flight_crouch}")
        _require(0 <= self.transfer <= 1,
                 f"control.stairs_plan.transfer must be in [0, 1], got {self.transfer}")
        _require(self.edge_lift >= 0,
                 f"control.stairs_plan.edge_lift must be >= 0 m, got {self.edge_lift}")
        _require(0 <= self.trunk_share <= 1,
                 f"control.stairs_plan.trunk_share must be in [0, 1], got {self.trunk_share}")
        _require(0 < self.rise_fraction <= 1,
                 f"control.stairs_plan.rise_fraction must be in (0, 1], got {self.rise_fraction}")


@dataclasses.dataclass(frozen=True)
class ControlConfig:
    """How the policy's action becomes a joint command: q_cmd = clip(q_ref + w * S * a)."""

    weight: float = 0.2  # w, the paper's RL weight; 0 plays the reference alone
    reference: bool = True  # False: plain RL, q_cmd = clip(q_zero + S * a)
    span_fraction: float = 0.5  # S = span_fraction * (upper - lower) per joint
    capture_step: CaptureStepConfig = dataclasses.field(default_factory=CaptureStepConfig)
    stairs_plan: StairsPlanConfig = dataclasses.field(default_factory=StairsPlanConfig)

    @property
    def action_weight(self) -> float:
        """The factor on S * a in q_cmd: w with the reference, 1 for plain RL."""
        return float(self.weight) if self.reference else 1.0

    def __post_init__(self) -> None:
        _require(0.0 <= self.weight <= 1.0, f"weight must be in [0, 1], got {self.weight}")
        _require(0.0 < self.span_fraction <= 1.0,
                 f"control.span_fraction must be in (0, 1], got {self.span_fraction}")
        _require(self.reference or not self.capture_step.enabled,
                 "control.capture_step moves the reference's footholds: it needs "
                 "control.reference")


@dataclasses.dataclass(frozen=True)
class FallConfig:
    """When the robot counts as fallen (ends an episode as ``terminated``)."""

    min_height: float = 0.12  # m, trunk origin (hip-roll axes) height above the ground under it
    max_tilt: float = 0.7854  # rad (45 deg), angle between the trunk's z axis and world z

    def __post_init__(self) -> None:
        _require(self.min_height > 0, f"fall.min_height must be > 0 m, got {self.min_height}")
        _require(0 < self.max_tilt < 3.1416, f"fall.max_tilt must be in (0, pi), got {self.max_tilt}")


@dataclasses.dataclass(frozen=True)
class Scenario:
    """Everything that defines one simulated set-up of the KHR-3HV."""

    gait: GaitConfig = dataclasses.field(default_factory=GaitConfig)
    sim: SimConfig = dataclasses.field(default_factory=SimConfig)
    control: ControlConfig = dataclasses.field(default_factory=ControlConfig)
    fall: FallConfig = dataclasses.field(default_factory=FallConfig)
    initial_joint_noise: float = 0.02  # rad, std of Gaussian noise on the initial joint angles

    def __post_init__(self) -> None:
        _require(self.initial_joint_noise >= 0,
                 f"initial_joint_noise must be >= 0 rad, got {self.initial_joint_noise}")




@dataclasses.dataclass(frozen=True)
class PerturbationConfig:
    """The paper's pushes (section III-C): once per gait cycle, at a random moment, a force on
    the trunk along a random world axis (random sign). Impulse = force * duration."""

    enabled: bool = False
    force_min: float = 10.0  # N
    force_max: float = 300.0  # N
    duration: float = 0.005  # s: one 5 ms physics step, so 10-300 N is 0.05-1.5 N s
    pushes_per_cycle: int = 1
    # Training variants of the schedule's shape (every evaluation plays the paper's:
    # ``evaluate.run_env_config``): the world axes a push may act along, and pushes in one gait
    # cycle of every ``every_cycles`` (the rest undisturbed).
    axes: str = "xyz"
    every_cycles: int = 1
    # ... and this share of the episodes without any push (each episode draws it; 0 draws
    # nothing, so the schedule stays the paper's bit for bit): with env.saturation_grace,
    # the walking the FERL criterion measures, undisturbed, keeps being charged.
    calm_fraction: float = 0.0

    def __post_init__(self) -> None:
        _require(0 <= self.force_min <= self.force_max,
                 f"perturbation force range must satisfy 0 <= force_min <= force_max, got "
                 f"[{self.force_min}, {self.force_max}] N")
        _require(self.force_max > 0, f"perturbation.force_max must be > 0 N, got {self.force_max}")
        _require(self.duration > 0, f"perturbation.duration must be > 0 s, got {self.duration}")
        _require(self.pushes_per_cycle >= 1,
                 f"perturbation.pushes_per_cycle must be >= 1, got {self.pushes_per_cycle}")
        _require(len(self.axes) > 0 and set(self.axes) <= set("xyz")
                 and len(set(self.axes)) == len(self.axes),
                 f"perturbation.axes must be distinct letters of xyz, got {self.axes!r}")
        _require(self.every_cycles >= 1,
                 f"perturbation.every_cycles must be >= 1, got {self.every_cycles}")
        _require(0 <= self.calm_fraction < 1,
                 f"perturbation.calm_fraction must be in [0, 1), got {self.calm_fraction}")


TASKS = ("walk", "stairs")


def _check_range(where: str, bounds: tuple[float, float], low: float) -> None:
    _require(len(bounds) == 2 and low <= bounds[0] <= bounds[1],
             f"{where} must be [MIN, MAX] with {low:g} <= MIN <= MAX, got {list(bounds)}")


@dataclasses.dataclass(frozen=True)
class RandomizationConfig:
    """Training only: domain randomisation, drawn anew for every episode (off by default).

    Each range is a uniform draw; (1, 1), 0 or a probability of 0 leaves that quantity at the
    model's value. What is drawn and how it reaches the plant: ``drake_ferl.randomization``.
    """

    enabled: bool = False
    ground_friction_scale: tuple[float, float] = (0.6, 1.4)  # x the ground's mu (static, dynamic)
    trunk_mass_scale: tuple[float, float] = (0.85, 1.15)  # x the trunk's mass and inertia
    trunk_com_offset: float = 0.01  # m, each axis of the trunk's CoM moves by up to this
    servo_kp_scale: tuple[float, float] = (0.8, 1.2)  # x each servo's kp, joint by joint
    servo_kd_scale: tuple[float, float] = (0.8, 1.2)  # x each servo's kd, joint by joint
    latency_probability: float = 0.5  # the episode's actions arrive one control step late

    def __post_init__(self) -> None:
        for name in ("ground_friction_scale", "trunk_mass_scale", "servo_kp_scale",
                     "servo_kd_scale"):
            _check_range(f"env.randomization.{name}", getattr(self, name), 1e-3)
        _require(0 <= self.trunk_com_offset <= 0.05,
                 f"env.randomization.trunk_com_offset must be in [0, 0.05] m, "
                 f"got {self.trunk_com_offset}")
        _require(0 <= self.latency_probability <= 1,
                 f"env.randomization.latency_probability must be in [0, 1], "
                 f"got {self.latency_probability}")


@dataclasses.dataclass(frozen=True)
class EnvConfig:
    """The Gymnasium task around a Scenario: reward, episode length, observation options."""

    task: str = "walk"  # walk (Table III task I) or stairs (task II)
    reward: str = "paper"  # reward variant, see drake_ferl.rewards.REWARDS
    episode_seconds: float = 25.0  # truncation: the paper's 5000 steps of 5 ms
    target_speed: float = 0.3  # m/s, the v_x target of Table III
    include_phase: bool = False  # append [sin, cos] of the gait phase to the observation
    perturbation: PerturbationConfig = dataclasses.field(default_factory=PerturbationConfig)
    randomization: RandomizationConfig = dataclasses.field(default_factory=RandomizationConfig)
    # Episode rules that the paper leaves unstated; they change no term of Table III.
    # Stairs: the trunk at StairsConfig.success_x ends the episode (terminated, a success),
    # so that the negative living reward asks to get there "as soon as possible".
    end_at_top: bool = True
    # A fall pays the living reward of the steps it cuts off when that reward is negative
    # (the stairs' r_l = -2). Without it, falling at once is the best return on the stairs:
    # with Table III literally (False), both stairs trainings learned to fall within 0.5 s.
    # No effect on walking (r_l = +1: a fall already forgoes it).
    charge_falls: bool = True
    # At most this many steps are charged (None: all the steps the fall cuts off). About
    # 1 / (1 - gamma) steps make a fall cost more than standing still for PPO's discounted
    # return, without the fall dominating the return as a whole episode's charge does.
    fall_charge_cap: int | None = None
    # The servo_effort reward's cost of a control step in which a servo saturated (1: the
    # step earns nothing for being alive). Read by no other reward.
    saturation_cost: float = 1.0
    # Seconds from each push's start in which that cost is not charged (0: always charged):
    # a step that overlaps [push time, push time + grace) is a pushed step. The FERL criterion
    # (servos saturated < 5 %) is measured walking alone, and a recovery may need full torque.
    saturation_grace: float = 0.0

    def __post_init__(self) -> None:
        _require(self.saturation_cost >= 0,
                 f"env.saturation_cost must be >= 0, got {self.saturation_cost}")
        _require(self.saturation_grace >= 0,
                 f"env.saturation_grace must be >= 0 s, got {self.saturation_grace}")
        _require(self.task in TASKS, f"unknown task {self.task!r} (known: {', '.join(TASKS)})")
        _require(self.episode_seconds > 0,
                 f"env.episode_seconds must be > 0 s, got {self.episode_seconds}")
        _require(self.fall_charge_cap is None or self.fall_charge_cap >= 1,
                 f"env.fall_charge_cap must be >= 1 step or null, got {self.fall_charge_cap}")

    def goal_x(self, sim: SimConfig) -> float | None:
        """World x of the trunk that ends an episode as a success (the stairs' top), or None."""
        return sim.stairs.success_x if self.task == "stairs" and self.end_at_top else None


@dataclasses.dataclass(frozen=True)
class PPOConfig:
    """SB3 PPO settings; the defaults are the paper's Table I where it gives one."""

    buffer_size: int = 20480  # Table I: samples per update, = n_steps * n_envs
    batch_size: int = 2048  # Table I
    learning_rate: float = 3e-4  # Table I
    ent_coef: float = 0.005  # Table I "beta"
    clip_range: float = 0.2  # Table I "epsilon"
    gae_lambda: float = 0.95  # Table I "lambda"
    n_epochs: int = 4  # Table I "num_epoch"
    gamma: float = 0.99  # not in Table I; ML-Agents' and SB3's default
    hidden_units: int = 512  # Table I: 3 hidden layers of 512, for the policy and the value
    hidden_layers: int = 3
    log_std_init: float = -1.0  # initial action std exp(-1) = 0.37; SB3's 0 (std 1) made
    # a w = 0.2 prototype fall in roll after 1.4 s on average, -1 after 2.9 s (design.md 5)
    normalize_observations: bool = True  # Table I "normalize: true" (VecNormalize)
    normalize_rewards: bool = False  # ML-Agents normalises inputs only
    target_kl: float | None = None  # not in Table I: stop an update's epochs early when the
    # approximate KL to the old policy passes 1.5 * target_kl (SB3); None = never
    torch_threads: int = 2
    # Exploration noise in time (not in Table I). 0: SB3's, white, drawn anew every control
    # step. > 0 s: each env's noise is an Ornstein-Uhlenbeck process of unit variance with this
    # correlation time, times the policy's std, so that a deviation persists over part of a
    # step (white noise at 50 Hz is mostly filtered out by the servos); every action keeps the
    # marginal N(mean, std^2) that PPO's ratios use (drake_ferl.rollout_workers).
    noise_correlation_time: float = 0.0
    # A variant beyond the paper: the policy averaged with its own left-right mirror image
    # (drake_ferl.symmetric_policy), so both legs learn every recovery. It needs init_from: the
    # source's normalisation statistics (the observations' symmetrized) stay fixed.
    symmetric_policy: bool = False

    def __post_init__(self) -> None:
        for name in ("buffer_size", "batch_size", "n_epochs", "hidden_units", "hidden_layers",
                     "torch_threads"):
            _require(getattr(self, name) >= 1, f"ppo.{name} must be >= 1, got {getattr(self, name)}")
        _require(self.learning_rate > 0, f"ppo.learning_rate must be > 0, got {self.learning_rate}")
        _require(0 < self.gamma <= 1, f"ppo.gamma must be in (0, 1], got {self.gamma}")
        _require(self.target_kl is None or self.target_kl > 0,
                 f"ppo.target_kl must be > 0 or null, got {self.target_kl}")
        _require(self.noise_correlation_time >= 0,
                 f"ppo.noise_correlation_time must be >= 0 s, got {self.noise_correlation_time}")


def _check_curriculum(section: str, start_name: str, start: float, step: float,
                      promote_at: float, unit: str) -> None:
    """A curriculum starts above zero, rises by a positive step, and promotes at a fraction."""
    _require(start > 0, f"{section}.{start_name} must be > 0 {unit}, got {start}")
    _require(step > 0, f"{section}.step must be > 0 {unit}, got {step}")
    _require(0 < promote_at <= 1, f"{section}.promote_at must be in (0, 1], got {promote_at}")


@dataclasses.dataclass(frozen=True)
class PushCurriculum:
    """Training only: start the pushes weak and make them stronger as the policy copes.

    Episodes first push with at most ``start_force_max``; after every PPO update in which at
    least ``promote_at`` of the finished training episodes lasted the whole episode, the
    ceiling rises by ``step`` up to ``env.perturbation.force_max`` (the paper's 300 N)."""

    enabled: bool = False
    start_force_max: float = 50.0  # N; the reference alone survives single pushes this strong
    step: float = 25.0  # N
    promote_at: float = 0.5  # fraction of an update's finished episodes that last 25 s

    def __post_init__(self) -> None:
        _check_curriculum("push_curriculum", "start_force_max", self.start_force_max, self.step,
                          self.promote_at, "N")


@dataclasses.dataclass(frozen=True)
class StairsCurriculum:
    """Training only: start on low steps and raise them as the policy climbs.

    Episodes first climb steps of ``start_rise``; after every PPO update in which at least
    ``promote_at`` of the finished training episodes reached the top (exploration noise trips
    the robot: at 2 mm, 22-47 % of a w = 0.2 training's episodes did), the rise grows by
    ``step`` up to ``scenario.sim.stairs.rise`` (the task's own stairs, which evaluation uses).
    The reference gait alone reaches the top of 2 mm steps in 5 of 5 episodes, of 5 mm ones in
    2 of 5, and of 10 or 15 mm ones never (``evaluate --reference-only --task stairs --rise``)."""

    enabled: bool = False
    start_rise: float = 0.002  # m
    step: float = 0.001  # m
    promote_at: float = 0.3  # fraction of an update's finished episodes that reach the top

    def __post_init__(self) -> None:
        _check_curriculum("stairs_curriculum", "start_rise", self.start_rise, self.step,
                          self.promote_at, "m")


@dataclasses.dataclass(frozen=True)
class TrainConfig:
    """One training run: the scenario, the task, PPO, and the budget."""

    scenario: Scenario = dataclasses.field(default_factory=Scenario)
    env: EnvConfig = dataclasses.field(default_factory=EnvConfig)
    ppo: PPOConfig = dataclasses.field(default_factory=PPOConfig)
    timesteps: int = 400_000  # env steps (control periods) in all, over every env
    n_envs: int = 4  # envs that collect each update's samples together (actions batched per worker)
    workers: int = 2  # processes the envs are dealt to (at most n_envs; 1: this process),
    # each stepping its envs with its own copy of the policy (drake_ferl.rollout_workers)
    seed: int = 0
    checkpoint_every: int = 40_960  # env steps between checkpoints (two default updates)
    push_curriculum: PushCurriculum = dataclasses.field(default_factory=PushCurriculum)
    stairs_curriculum: StairsCurriculum = dataclasses.field(default_factory=StairsCurriculum)
    init_from: str | None = None  # warm start: a run folder (or model .zip) whose weights and
    # observation statistics start this run, e.g. a flat-ground walker fine-tuned with pushes;
    # from another weight w, the action head is rescaled to keep w * a (train.keep_commands)
    init_reset_std: bool = False  # with init_from: the action std starts at exp(ppo.log_std_init)
    # instead of the source's (a flat-ground walker's learned std, about 0.37, trips the robot
    # under pushes more than the pushes do; the stairs walker learned at std 0.018)

    def __post_init__(self) -> None:
        _require(self.timesteps >= 1, f"timesteps must be >= 1, got {self.timesteps}")
        _require(self.n_envs >= 1, f"n_envs must be >= 1, got {self.n_envs}")
        _require(self.workers >= 1, f"workers must be >= 1, got {self.workers}")
        _require(self.seed >= 0, f"seed must be >= 0, got {self.seed}")
        _require(self.checkpoint_every >= 1,
                 f"checkpoint_every must be >= 1, got {self.checkpoint_every}")
        _require(not self.push_curriculum.enabled or self.env.perturbation.enabled,
                 "push_curriculum.enabled needs env.perturbation.enabled")
        _require(not self.push_curriculum.enabled
                 or self.env.perturbation.force_min <= self.push_curriculum.start_force_max,
                 f"push_curriculum.start_force_max ({self.push_curriculum.start_force_max} N) "
                 f"must be >= env.perturbation.force_min ({self.env.perturbation.force_min} N)")
        _require(not self.init_reset_std or self.init_from is not None,
                 "init_reset_std needs init_from (a run without a warm start starts at "
                 "ppo.log_std_init anyway)")
        _require(not self.ppo.symmetric_policy or self.init_from is not None,
                 "ppo.symmetric_policy needs init_from: the run keeps the source's observation "
                 "statistics, symmetrized, fixed")
        stairs = self.stairs_curriculum
        _require(not stairs.enabled or (self.env.task == "stairs" and self.env.end_at_top),
                 "stairs_curriculum.enabled needs env.task: stairs and env.end_at_top")
        _require(not stairs.enabled or stairs.start_rise <= self.scenario.sim.stairs.rise,
                 f"stairs_curriculum.start_rise ({stairs.start_rise} m) must be <= "
                 f"scenario.sim.stairs.rise ({self.scenario.sim.stairs.rise} m)")
        _require(not (self.env.randomization.enabled and self.scenario.sim.servo_torque_speed),
                 "env.randomization changes the servos' gains, which sim.servo_torque_speed "
                 "reads once: use one or the other")
        _require(self.ppo.buffer_size % self.n_envs == 0,
                 f"ppo.buffer_size ({self.ppo.buffer_size}) must be a multiple of n_envs "
                 f"({self.n_envs})")

    @property
    def n_steps(self) -> int:
        """Steps per env per PPO update."""
        return self.ppo.buffer_size // self.n_envs
