"""The capture-point push bounds: the formula against a simulated pendulum, the robot's
numbers against Drake's own plant, and the command."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from drake_ferl import push_bounds
from drake_ferl.config import GaitConfig, Scenario
from drake_ferl.config_io import load_config
from drake_ferl.kinematics import leg_ik
from drake_ferl.robot import load_robot

FAST_GAIT = Path(__file__).resolve().parents[1] / "drake_ferl" / "configs" / "gait_fast.yaml"


def _recovers_with_one_step(xi0: float, omega: float, edge: float, length: float,
                            seconds: float) -> bool:
    """Integrate the LIPM's capture point, xi' = omega (xi - p), with the CoP p at the sole's
    edge until the step lands ``length`` ahead; recovered if xi is then inside the new sole."""
    xi, dt = xi0, 1e-6
    for _ in range(int(round(seconds / dt))):
        xi += omega * (xi - edge) * dt
    return xi <= length + edge


def test_the_one_step_bound_is_where_a_simulated_pendulum_stops_recovering():
    omega, edge, length, seconds = 7.0, 0.0475, 0.054, 0.092
    d1 = push_bounds.capture_distances(omega, edge, length, seconds)["1"]
    low, high = 0.0, 1.0
    for _ in range(30):
        mid = 0.5 * (low + high)
        low, high = (mid, high) if _recovers_with_one_step(mid, omega, edge, length, seconds) else (low, mid)
    assert d1 == pytest.approx(low, abs=2e-5)


def test_more_steps_recover_more_and_converge_to_the_limit():
    d = push_bounds.capture_distances(7.0, 0.03, 0.05, 0.08, steps=40)
    values = [d[str(n)] for n in range(41)]
    assert all(b > a for a, b in zip(values, values[1:], strict=False))
    assert values[-1] == pytest.approx(d["inf"], rel=1e-9)
    assert d["0"] == 0.03


def test_the_com_height_is_drakes_for_the_robot_standing_in_the_gaits_first_pose():
    """Against the diagram's own initial state (its plant, soles on the ground), not the
    whole-body model the bound uses."""
    from drake_ferl.diagram import build_diagram, set_initial_state

    gait = load_config(GaitConfig, FAST_GAIT)
    robot = load_robot()
    scenario = Scenario(gait=gait, initial_joint_noise=0.0)
    ferl = build_diagram(scenario, action_source="zero", include_pusher=False)
    context = ferl.diagram.CreateDefaultContext()
    set_initial_state(ferl, context)
    plant_context = ferl.plant.GetMyContextFromRoot(context)
    z = ferl.plant.CalcCenterOfMassPositionInWorld(plant_context, [ferl.model])[2]
    assert push_bounds.standing_com_height(gait, robot) == pytest.approx(z, abs=2e-3)


def test_the_bounds_of_the_fast_gait():
    gait = load_config(GaitConfig, FAST_GAIT)
    robot = load_robot()
    result = push_bounds.push_bounds(gait, robot)
    omega = result["omega_per_s"]
    assert omega == pytest.approx(math.sqrt(9.81 / result["com_height_m"]))
    # REPORT.md's estimate: 300 N for 5 ms moves the capture point by about 146 mm
    assert 300 * 0.005 / robot.total_mass / omega == pytest.approx(0.146, abs=0.003)
    for name, bound in result["bounds"].items():
        dv = bound["delta_v"]
        assert dv["0"] < dv["1"] < dv["2"] < dv["inf"], name
        assert bound["impulse_Ns"]["1"] == pytest.approx(dv["1"] * robot.total_mass)
        step = bound["step"]
        q = leg_ik(np.array(step["target"]), robot.legs["left"])  # reachable, within limits
        cols = robot.leg_slice("left")
        assert np.all(q >= robot.lower[cols]) and np.all(q <= robot.upper[cols])
    length, width = robot.legs["left"].sole_size
    assert result["bounds"]["forward"]["delta_v"]["0"] == pytest.approx(omega * length / 2)
    assert result["bounds"]["sideways"]["delta_v"]["0"] == pytest.approx(omega * width / 2)


def test_the_command_writes_json_and_refuses_a_bad_gait(tmp_path, capsys):
    out, plot = tmp_path / "b.json", tmp_path / "jump.png"
    assert push_bounds.main(["--gait", str(FAST_GAIT), "--json", str(out), "--plot", str(plot)]) == 0
    assert "| forward |" in capsys.readouterr().out
    assert set(json.loads(out.read_text())["bounds"]) == {"forward", "backward", "sideways"}
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert push_bounds.main(["--gait", str(tmp_path / "none.yaml")]) == 2
    assert "does not exist" in capsys.readouterr().err
