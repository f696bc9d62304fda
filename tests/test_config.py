"""Config loading: every bad field is reported by name; round trips are lossless."""

from __future__ import annotations

import pytest

from drake_ferl.config import GaitConfig, Scenario, SimConfig, StairsConfig
from drake_ferl.config_io import ConfigError, from_dict, load_config, save_yaml, to_dict
from drake_ferl.terrain import ground_height, stairs_sdf


def test_scenario_round_trips_through_yaml(tmp_path):
    scenario = Scenario(gait=GaitConfig(step_length=0.07), sim=SimConfig(terrain="stairs"))
    save_yaml(tmp_path / "s.yaml", scenario)
    assert load_config(Scenario, tmp_path / "s.yaml") == scenario


@pytest.mark.parametrize(("data", "message"), [
    ({"gait": {"period": -0.5}}, "gait: gait.period must be > 0 s, got -0.5"),
    ({"gait": {"periode": 1}}, "unknown config field gait.periode"),
    ({"sim": {"time_step": "5ms"}}, "config field sim.time_step must be a number"),
    ({"sim": {"control_period": 0.012}}, "whole multiple of sim.time_step"),
    ({"sim": {"terrain": "ice"}}, "sim.terrain must be flat or stairs"),
    ({"sim": {"stairs": {"count": 0}}}, "stairs.count must be >= 1"),
    ({"control": {"reference": "yes"}}, "control.reference must be true or false"),
    ({"control": {"weight": 2}}, "weight must be in [0, 1], got 2.0"),
    ({"gait": 3}, "gait must be a mapping"),
])
def test_bad_fields_are_named(data, message):
    with pytest.raises(ConfigError) as error:
        from_dict(Scenario, data)
    assert message in str(error.value)


def test_missing_config_file(tmp_path):
    with pytest.raises(ConfigError, match="does not exist"):
        load_config(GaitConfig, tmp_path / "none.yaml")


def test_to_dict_is_plain_data():
    data = to_dict(Scenario())
    assert data["gait"]["period"] == GaitConfig().period
    assert isinstance(data["sim"]["stairs"], dict)


def test_stairs_geometry():
    stairs = StairsConfig(rise=0.02, run=0.15, count=3, start_x=0.3)
    sim = SimConfig(terrain="stairs", stairs=stairs)
    assert ground_height(0.29, sim) == 0.0
    assert ground_height(0.31, sim) == pytest.approx(0.02)
    assert ground_height(0.46, sim) == pytest.approx(0.04)
    assert ground_height(5.0, sim) == pytest.approx(0.06)  # the landing
    assert ground_height(1.0, SimConfig()) == 0.0
    text = stairs_sdf(stairs)
    assert text.count("<collision") == 3


def test_stairs_are_solid_in_drake():
    """A ball dropped on the second step comes to rest on top of it."""
    from pydrake.geometry import Sphere
    from pydrake.math import RigidTransform
    from pydrake.multibody.plant import AddMultibodyPlant, CoulombFriction, MultibodyPlantConfig
    from pydrake.multibody.tree import SpatialInertia
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder

    from drake_ferl.terrain import add_terrain

    stairs = StairsConfig(rise=0.02, run=0.15, count=3, start_x=0.3)
    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlant(MultibodyPlantConfig(time_step=0.005), builder)
    add_terrain(plant, SimConfig(terrain="stairs", stairs=stairs))
    ball = plant.AddRigidBody("ball", plant.AddModelInstance("ball"),
                              SpatialInertia.SolidSphereWithMass(0.1, 0.01))
    plant.RegisterCollisionGeometry(ball, RigidTransform(), Sphere(0.01), "ball",
                                    CoulombFriction(0.8, 0.8))
    plant.Finalize()
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    plant.SetFreeBodyPose(context, ball, RigidTransform([0.52, 0.0, 0.1]))
    simulator.AdvanceTo(1.0)
    z = plant.EvalBodyPoseInWorld(context, ball).translation()[2]
    assert z == pytest.approx(0.04 + 0.01, abs=2e-3)


def test_the_trunk_passes_through_the_stairs_but_rests_on_the_ground():
    """terrain.add_terrain: the trunk's box has no contact with the step boxes (box-box point
    contact crashed libccd), but it still has with the ground, and the soles with the steps."""
    import numpy as np
    from pydrake.math import RigidTransform, RollPitchYaw

    from drake_ferl.diagram import build_diagram

    ferl = build_diagram(Scenario(sim=SimConfig(terrain="stairs")), action_source="zero")
    plant = ferl.plant
    context = plant.GetMyMutableContextFromRoot(ferl.diagram.CreateDefaultContext())
    # The robot lying on its back across the first steps, trunk and soles in the boxes.
    plant.SetFreeBodyPose(context, plant.GetBodyByName("trunk"),
                          RigidTransform(RollPitchYaw(0.0, -np.pi / 2, 0.0), [0.30, 0.0, 0.012]))
    query = plant.get_geometry_query_input_port().Eval(context)
    inspector = query.inspector()

    def body(geometry_id):
        return plant.GetBodyFromFrameId(inspector.GetFrameId(geometry_id)).name()

    pairs = {frozenset((body(p.id_A), body(p.id_B))) for p in query.ComputePointPairPenetration()}
    trunk_pairs = {pair for pair in pairs if "trunk" in pair}
    assert trunk_pairs and all("stairs" not in pair for pair in trunk_pairs)
    assert any("stairs" in pair and "trunk" not in pair for pair in pairs)  # the soles


def test_the_robot_model_is_named_relative_to_the_package(tmp_path):
    import warnings

    from drake_ferl.config import DEFAULT_SDF, MODEL_DIR, SimConfig, resolve_sdf
    from drake_ferl.config_io import to_dict

    assert to_dict(SimConfig())["sdf"] == "khr3hv.sdf"  # no machine's path in a run's config
    assert SimConfig().sdf_path == DEFAULT_SDF == MODEL_DIR / "khr3hv.sdf"
    own = tmp_path / "mine.sdf"
    own.write_text(DEFAULT_SDF.read_text())
    assert resolve_sdf(str(own)) == own
    with warnings.catch_warnings(record=True) as caught:  # an old folder's absolute path
        warnings.simplefilter("always")
        assert resolve_sdf("/elsewhere/machine/sdf/khr3hv.sdf") == DEFAULT_SDF
    assert "does not exist here" in str(caught[0].message)
    with pytest.raises(ConfigError, match="robot model /nowhere/robot.sdf does not exist"):
        resolve_sdf("/nowhere/robot.sdf")


def test_a_config_file_extends_its_base_section_by_section(tmp_path):
    """``base:``: the base's fields, then this file's over them (nested mappings merge)."""
    from drake_ferl.config import TrainConfig

    (tmp_path / "configs").mkdir()
    (tmp_path / "grand.yaml").write_text(
        "scenario: {control: {weight: 0.2}}\ntimesteps: 1000\n")
    (tmp_path / "configs" / "parent.yaml").write_text(
        "base: ../grand.yaml\n"
        "env: {saturation_cost: 4.0, perturbation: {enabled: true, force_max: 200.0}}\n"
        "ppo: {learning_rate: 1.0e-4}\n")
    (tmp_path / "configs" / "child.yaml").write_text(
        "base: parent.yaml\nenv: {saturation_cost: 10.0, perturbation: {force_max: 100.0}}\n")
    child = load_config(TrainConfig, tmp_path / "configs" / "child.yaml")
    assert child.env.saturation_cost == 10.0 and child.env.perturbation.force_max == 100.0
    assert child.env.perturbation.enabled and child.env.perturbation.force_min == 10.0
    assert child.ppo.learning_rate == 1.0e-4 and child.scenario.control.weight == 0.2
    assert child.timesteps == 1000
    parent = load_config(TrainConfig, tmp_path / "configs" / "parent.yaml")
    assert parent.env.saturation_cost == 4.0 and parent.env.perturbation.force_max == 200.0


@pytest.mark.parametrize(("files", "message"), [
    ({"a.yaml": "base: a.yaml\n"}, "its bases form a loop"),
    ({"a.yaml": "base: b.yaml\n", "b.yaml": "base: a.yaml\n"}, "its bases form a loop"),
    ({"a.yaml": "base: missing.yaml\n"}, "missing.yaml does not exist \\(the base of"),
    ({"a.yaml": "base: [b.yaml]\n"}, "base must be a file name, got \\['b.yaml'\\]"),
    ({"a.yaml": "base: b.yaml\n", "b.yaml": "timestep: 3\n"}, "a.yaml: unknown config field"),
])
def test_bad_bases_are_named(tmp_path, files, message):
    from drake_ferl.config import TrainConfig

    for name, text in files.items():
        (tmp_path / name).write_text(text)
    with pytest.raises(ConfigError, match=message):
        load_config(TrainConfig, tmp_path / "a.yaml")


def test_every_shipped_config_loads():
    """Each of drake_ferl/configs loads as what it configures (the ``base:`` chains too)."""
    from pathlib import Path

    import drake_ferl
    from drake_ferl.config import StairsPlanConfig, TrainConfig

    configs = sorted((Path(drake_ferl.__file__).parent / "configs").glob("*.yaml"))
    assert len(configs) > 40
    for path in configs:
        if path.stem.startswith("gait_") or path.stem.endswith("_gait"):
            load_config(GaitConfig, path)
        elif path.stem.endswith("_plan"):
            load_config(StairsPlanConfig, path)
        elif not path.stem.startswith("sweep_"):  # a sweep grid, tested in test_sweep
            load_config(TrainConfig, path)
