"""The KHR-3HV FERL task as a Gymnasium env over Drake's Simulator.

Registered (on ``import drake_ferl``) as ``drake_ferl/KHR3HV-Walk-v0`` and
``drake_ferl/KHR3HV-Stairs-v0``::

    env = gymnasium.make("drake_ferl/KHR3HV-Walk-v0", weight=0.2)

Each step fixes the action on the diagram's exported ``action`` port, advances the simulator
by one control period, and reads the observation port. The diagram comes from the one builder
(``diagram.build_diagram``), so the env, ``play``, ``evaluate`` and the Monte Carlo analysis
simulate the same system.

Episodes end as ``terminated`` on a fall (``FallConfig``: trunk origin below 0.12 m above the
ground under it, or tilted past 45 degrees) or, on the stairs, at the top
(``EnvConfig.end_at_top``, ``info["reached_goal"]``), and as ``truncated`` at
``episode_seconds`` (25 s, the paper's 5000 steps of 5 ms) or when the simulator fails
(``info["simulator_error"]``). With ``EnvConfig.charge_falls`` a fall's step also carries the
``fall`` term: the negative living reward of the steps it cut off (stairs only).

With ``EnvConfig.randomization.enabled`` each episode also draws its own ground friction,
trunk mass and centre of mass, servo gains and action latency (``drake_ferl.randomization``;
``info["domain"]`` at reset says what was drawn).
"""

from __future__ import annotations

import dataclasses
from typing import Any

import gymnasium as gym
import numpy as np

from drake_ferl.config import EnvConfig, GaitConfig, PerturbationConfig, Scenario, StairsConfig
from drake_ferl.config_io import ConfigError, from_dict, with_overrides
from drake_ferl.diagram import build_diagram
from drake_ferl.randomization import DomainRandomizer, sample_domain
from drake_ferl.rollout import Rollout, episode_rules, episode_step
from drake_ferl.systems.observer import observation_bound
from drake_ferl.systems.pusher import Push


def episode_pushes(rng: np.random.Generator, config: EnvConfig, period: float) -> list[Push]:
    """The push schedule of one episode (none when pushes are off). Drawn first from the
    episode's generator, before the initial-state noise, by the env and by ``evaluate``
    alike, so the same seed gives the same episode in both."""
    if not config.perturbation.enabled:
        return []
    return sample_pushes(rng, config.perturbation, period, config.episode_seconds)


def sample_pushes(rng: np.random.Generator, perturbation: PerturbationConfig, period: float,
                  seconds: float) -> list[Push]:
    """The paper's push schedule: in each gait cycle, ``pushes_per_cycle`` pushes at uniform
    random moments, each with a uniform random force along a random world axis and sign.
    ``perturbation.axes``, ``every_cycles`` and ``calm_fraction`` narrow it (a training
    variant): only those axes, only every ``every_cycles``-th cycle (the first cycle
    included), and no push at all in a ``calm_fraction`` of the episodes."""
    if perturbation.calm_fraction > 0 and rng.uniform() < perturbation.calm_fraction:
        return []
    axes = ["xyz".index(axis) for axis in perturbation.axes]
    pushes = []
    for cycle in range(0, int(np.ceil(seconds / period)), perturbation.every_cycles):
        for _ in range(perturbation.pushes_per_cycle):
            t = (cycle + rng.uniform()) * period
            if t >= seconds:
                continue
            force = np.zeros(3)
            force[axes[rng.integers(len(axes))]] = rng.choice([-1.0, 1.0]) * rng.uniform(
                perturbation.force_min, perturbation.force_max)
            pushes.append(Push(float(t), perturbation.duration, tuple(float(f) for f in force)))
    return sorted(pushes, key=lambda p: p.time)


def _warn_if_pushes_set_but_off(perturbation: PerturbationConfig | None) -> None:
    """Push settings given without ``enabled=True`` push nothing: say so, once."""
    if perturbation is None or perturbation.enabled:
        return
    defaults = PerturbationConfig()
    changed = [f.name for f in dataclasses.fields(PerturbationConfig)
               if getattr(perturbation, f.name) != getattr(defaults, f.name)]
    if changed:
        import warnings

        warnings.warn(f"perturbation sets {', '.join(changed)} but not enabled=True: this env "
                      f"pushes nothing", stacklevel=3)


def _as_config(cls, value, name):
    if value is None or isinstance(value, cls):
        return value
    if isinstance(value, dict):
        return from_dict(cls, value, name)
    raise ConfigError(f"{name} must be a {cls.__name__} or a mapping, got {type(value).__name__}")


class KHR3HVEnv(gym.Env):
    """FERL walking or stair climbing for the KHR-3HV.

    Observation: Table II's 20 numbers (``ObservationSystem``), plus [sin, cos] of the gait
    phase with ``include_phase=True``. Action: 10 floats in [-1, 1], the policy's a in
    q_cmd = clip(q_ref + w * S * a). Reward: the named terms of ``rewards.REWARDS[reward]``.

    Keyword options (each defaults to its config dataclass):
    ``task`` "walk" or "stairs"; ``weight`` w; ``reference`` (False: plain RL);
    ``perturbation`` True/False, a ``PerturbationConfig`` or a mapping of its fields;
    ``control_period`` and ``time_step`` (s); ``include_phase``; ``reward`` variant;
    ``episode_seconds``; ``gait`` (``GaitConfig`` or mapping); ``scenario`` (a whole
    ``Scenario``, overridden by the options above); ``env_config`` (a whole ``EnvConfig``);
    ``render_mode`` None or "human" (a live Meshcat view).
    """

    metadata = {"render_modes": ["human"], "render_fps": 50}

    def __init__(self, *, task: str | None = None, weight: float | None = None,
                 reference: bool | None = None, perturbation: Any = None,
                 control_period: float | None = None, time_step: float | None = None,
                 include_phase: bool | None = None, reward: str | None = None,
                 episode_seconds: float | None = None, gait: Any = None,
                 scenario: Scenario | None = None, env_config: EnvConfig | None = None,
                 render_mode: str | None = None) -> None:
        super().__init__()
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ConfigError(f"render_mode must be None or 'human', got {render_mode!r}")
        self.render_mode = render_mode
        if isinstance(perturbation, bool):
            perturbation = PerturbationConfig(enabled=perturbation)
        perturbation = _as_config(PerturbationConfig, perturbation, "perturbation")
        _warn_if_pushes_set_but_off(perturbation)
        config = with_overrides(env_config or EnvConfig(), task=task, include_phase=include_phase,
                                reward=reward, episode_seconds=episode_seconds,
                                perturbation=perturbation)
        base = scenario or Scenario()
        sim = with_overrides(base.sim, control_period=control_period, time_step=time_step,
                             terrain="stairs" if config.task == "stairs" else None)
        control = with_overrides(base.control, weight=weight, reference=reference)
        gait = _as_config(GaitConfig, gait, "gait") or base.gait
        self.scenario = dataclasses.replace(base, sim=sim, control=control, gait=gait)
        self.config = config
        self._meshcat = None
        if render_mode == "human":
            from drake_ferl.viewer import start_meshcat

            self._meshcat = start_meshcat()
        self._pending_stairs: StairsConfig | None = None  # set_stairs_rise, for the next reset
        self._build()
        size = self.ferl.observer.size
        self._obs_bound = observation_bound(config.include_phase).astype(np.float32)
        self.observation_space = gym.spaces.Box(-self._obs_bound, self._obs_bound, (size,),
                                                np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (self.ferl.robot.num_joints,), np.float32)
        self.control_period = sim.control_period
        self._episode_steps = int(round(config.episode_seconds / sim.control_period))
        self._rules = episode_rules(config, sim)
        self._steps = 0
        self._pushes: list[Push] = []
        self._late_action: np.ndarray | None = None
        self._last_obs = np.zeros(size, np.float32)

    def set_push_force_max(self, force_max: float) -> None:
        """Change the strongest push of the episodes from the next reset on (the training
        curriculum). Needs an env made with pushes on."""
        if not self.config.perturbation.enabled:
            raise ConfigError("set_push_force_max needs an env made with perturbation on")
        perturbation = with_overrides(self.config.perturbation, force_max=float(force_max))
        self.config = dataclasses.replace(self.config, perturbation=perturbation)

    def set_stairs_rise(self, rise: float) -> None:
        """Rebuild the diagram with stairs of step height ``rise`` (m) for the episodes from
        the next reset on (the training's riser curriculum). Needs the stairs task."""
        if self.config.task != "stairs":
            raise ConfigError("set_stairs_rise needs the stairs task")
        # Validated now (a bad rise fails here, not at some later reset); built at the next
        # reset, because the vector env calls this between updates, in mid-episode.
        self._pending_stairs = with_overrides(self.scenario.sim.stairs, rise=float(rise))

    def _build(self) -> None:
        """Build the diagram and its simulator for ``self.scenario``."""
        self.ferl = build_diagram(self.scenario, action_source="port",
                                  include_phase=self.config.include_phase,
                                  include_pusher=self.config.perturbation.enabled,
                                  meshcat=self._meshcat)
        self._rollout = Rollout(self.ferl)
        self._randomizer = (DomainRandomizer(self.ferl) if self.config.randomization.enabled
                            else None)
        self._context = self._rollout.context
        self._simulator = self._rollout.simulator
        self._plant_context = self.ferl.plant.GetMyContextFromRoot(self._context)

    # --- Gymnasium API ----------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if self._pending_stairs is not None:
            if self._pending_stairs != self.scenario.sim.stairs:
                sim = dataclasses.replace(self.scenario.sim, stairs=self._pending_stairs)
                self.scenario = dataclasses.replace(self.scenario, sim=sim)
                self._build()
            self._pending_stairs = None
        c = self.config
        self._pushes = episode_pushes(self.np_random, c, self.scenario.gait.period)
        self._rollout.reset(self.np_random, self._pushes)
        info = {"time": 0.0, "pushes": [dataclasses.asdict(p) for p in self._pushes]}
        self._late_action = None  # with one step of latency: the action that arrives next
        if self._randomizer is not None:
            domain = sample_domain(self.np_random, c.randomization, self.ferl.robot.num_joints)
            self._randomizer.apply(self._context, domain)
            if domain.latency_steps:
                self._late_action = np.zeros(self.action_space.shape)
            info["domain"] = dataclasses.asdict(domain)
        # Fixed once per episode; each step writes into it (cheaper than FixValue per step).
        self._action_value = self.ferl.action_port.FixValue(
            self._context, np.zeros(self.action_space.shape))
        self._steps = 0
        self._last_obs = self._observe()
        return self._last_obs, info

    def step(self, action):
        action = np.asarray(action, dtype=np.float64)
        if self._late_action is not None:  # randomised latency: last step's action acts now
            action, self._late_action = self._late_action, action.copy()
        self._action_value.GetMutableData().get_mutable_value().SetFromVector(action)
        t_start = self._context.get_time()
        t_next = (self._steps + 1) * self.control_period
        outcome = episode_step(self.ferl, self._simulator, t_next, self._rules,
                               self._episode_steps - self._steps - 1,
                               self._pushed_within_grace(t_start, t_next))
        state = outcome.state
        info: dict[str, Any] = {}
        if outcome.simulator_error is not None:  # e.g. the contact solver failing to converge
            # The same keys as a normal step: the training Monitor reads info["x"] at the end
            # of every episode, so a missing key here would crash training after all.
            info.update(simulator_error=outcome.simulator_error, time=self._context.get_time(),
                        reward_terms={}, fell=False, reached_goal=False,
                        x=float(state.position[0]), y=float(state.position[1]),
                        vx=float(state.velocity[0]), push_impulse=0.0)
            return self._last_obs, 0.0, False, True, info
        self._steps += 1
        terminated = outcome.fell or outcome.reached_goal
        truncated = (not terminated) and t_next >= self.config.episode_seconds - 1e-9
        self._last_obs = self._observe(outcome.plant_state)
        info.update(time=t_next, reward_terms=outcome.terms, fell=outcome.fell,
                    reached_goal=outcome.reached_goal,
                    x=float(state.position[0]), y=float(state.position[1]),
                    vx=float(state.velocity[0]),
                    push_impulse=self._impulse_between(t_start, t_next))
        return self._last_obs, float(sum(outcome.terms.values())), terminated, truncated, info

    def render(self):
        return None  # "human": the MeshcatVisualizer publishes as the simulation runs

    # --- helpers ----------------------------------------------------------------------------
    def _observe(self, plant_state: np.ndarray | None = None) -> np.ndarray:
        if plant_state is None or self.config.include_phase:
            obs = np.asarray(self.ferl.observation_port.Eval(self._context), dtype=np.float32)
        else:  # the observer's own selection, without a second read of the plant state
            obs = self.ferl.observer.observe(plant_state).astype(np.float32)
        return np.minimum(np.maximum(obs, -self._obs_bound), self._obs_bound)

    def _pushed_within_grace(self, t0: float, t1: float) -> bool:
        """Whether the step [t0, t1) overlaps [push time, push time + saturation_grace) of
        some push (never with a grace of 0): ``EpisodeRules.pushed``."""
        return self._rules.pushed(self._pushes, t0, t1)

    def _impulse_between(self, t0: float, t1: float) -> float:
        return sum(p.impulse for p in self._pushes if t0 <= p.time < t1)

    @property
    def pushes(self) -> list[Push]:
        """This episode's push schedule."""
        return list(self._pushes)

