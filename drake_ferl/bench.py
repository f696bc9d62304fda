"""``python -m drake_ferl.bench``: throughput of the simulation, measured on this machine.

It reports the real-time factor (simulated seconds per wall-clock second) of
- the closed-loop FERL diagram playing the reference gait (the Python reference, weighted
  adder and observer in place), stepped at the control period as play does, without and
  with the Pusher system;
- the bare plant: the same robot and the same reference trajectory, fed from a C++
  TrajectorySource, with no Python system at all, advanced in one AdvanceTo call.
Timing belongs here, never in the tests.
"""

from __future__ import annotations

import argparse
import dataclasses
import platform
import sys
import time
from pathlib import Path

import numpy as np

from drake_ferl.cli import UsageError, run_main, write_json
from drake_ferl.config import Scenario, with_overrides


@dataclasses.dataclass
class BenchConfig:
    seconds: float = 20.0  # simulated seconds per measurement
    repeats: int = 3  # the best of this many runs is reported


def _closed_loop_rtf(scenario: Scenario, seconds: float, include_pusher: bool) -> float:
    from drake_ferl.diagram import build_diagram
    from drake_ferl.rollout import Rollout

    rollout = Rollout(build_diagram(scenario, action_source="zero",
                                    include_pusher=include_pusher))
    rollout.reset()
    start = time.perf_counter()
    rollout.run(seconds)
    return seconds / (time.perf_counter() - start)


def _bare_plant_rtf(scenario: Scenario, seconds: float) -> float:
    from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import TrajectorySource
    from pydrake.trajectories import PiecewisePolynomial

    from drake_ferl.diagram import build_diagram, set_initial_state
    from drake_ferl.robot import add_robot
    from drake_ferl.terrain import add_terrain

    ferl = build_diagram(scenario, action_source="zero")  # for the gait and the initial pose
    sim = scenario.sim
    times = np.arange(0.0, seconds + sim.control_period, sim.control_period)
    reference = np.vstack([ferl.gait.joint_reference(times).T, ferl.gait.joint_rates(times).T])
    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlant(MultibodyPlantConfig(
        time_step=sim.time_step, discrete_contact_approximation=sim.contact_approximation),
        builder)
    model = add_robot(plant, sim.sdf)
    add_terrain(plant, sim)
    plant.Finalize()
    source = builder.AddSystem(TrajectorySource(
        PiecewisePolynomial.ZeroOrderHold(times, reference)))
    builder.Connect(source.get_output_port(), plant.get_desired_state_input_port(model))
    diagram = builder.Build()
    simulator = Simulator(diagram)
    # Same initial state as the FERL diagram: copy the plant positions over.
    ferl_context = ferl.diagram.CreateDefaultContext()
    set_initial_state(ferl, ferl_context)
    q0 = ferl.plant.GetPositions(ferl.plant.GetMyContextFromRoot(ferl_context))
    plant.SetPositions(plant.GetMyMutableContextFromRoot(simulator.get_mutable_context()), q0)
    simulator.Initialize()
    start = time.perf_counter()
    simulator.AdvanceTo(seconds)
    return seconds / (time.perf_counter() - start)


def measure(config: BenchConfig, scenario: Scenario) -> dict:
    """Best-of-``repeats`` real-time factors."""
    results = {
        "closed_loop_rtf": max(_closed_loop_rtf(scenario, config.seconds, False)
                               for _ in range(config.repeats)),
        "closed_loop_with_pusher_rtf": max(_closed_loop_rtf(scenario, config.seconds, True)
                                           for _ in range(config.repeats)),
        "bare_plant_rtf": max(_bare_plant_rtf(scenario, config.seconds)
                              for _ in range(config.repeats)),
    }
    results["closed_loop_fraction_of_bare"] = results["closed_loop_rtf"] / results["bare_plant_rtf"]
    results["settings"] = {"time_step": scenario.sim.time_step,
                           "control_period": scenario.sim.control_period,
                           "contact_approximation": scenario.sim.contact_approximation,
                           "simulated_seconds": config.seconds, "repeats": config.repeats,
                           "machine": f"{platform.machine()}, {platform.python_version()}"}
    return results


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m drake_ferl.bench", description=__doc__.split("\n")[0])
    p.add_argument("--seconds", type=float, help=f"simulated seconds (default {BenchConfig.seconds})")
    p.add_argument("--repeats", type=int, help=f"runs per figure (default {BenchConfig.repeats})")
    p.add_argument("--json", type=Path, help="also write the figures as JSON")
    return p


def _bench(args: argparse.Namespace) -> int:
    config = with_overrides(BenchConfig(), seconds=args.seconds, repeats=args.repeats)
    if config.seconds <= 0 or config.repeats < 1:
        raise UsageError(f"--seconds must be > 0 and --repeats >= 1, got {config.seconds}, "
                         f"{config.repeats}")
    scenario = Scenario()
    results = measure(config, scenario)
    s = results["settings"]
    print(f"plant step {s['time_step'] * 1e3:.1f} ms, control period "
          f"{s['control_period'] * 1e3:.1f} ms, {s['contact_approximation']} SAP, "
          f"best of {config.repeats} x {config.seconds:g} s simulated")
    print(f"  closed-loop FERL diagram (reference gait): {results['closed_loop_rtf']:6.1f} x real time")
    print(f"  the same with the Pusher system in place:  "
          f"{results['closed_loop_with_pusher_rtf']:6.1f} x real time")
    print(f"  bare plant, same trajectory from C++:      {results['bare_plant_rtf']:6.1f} x real time")
    print(f"  closed loop / bare plant:                  {results['closed_loop_fraction_of_bare']:6.0%}")
    if args.json:
        write_json(args.json, results)
    return 0


def main(argv: list[str] | None = None) -> int:
    return run_main(_bench, _parser(), argv)


if __name__ == "__main__":
    sys.exit(main())
