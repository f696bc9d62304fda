"""Shared fixtures: the robot model and a Drake plant of the SDF (built once per session)."""

from __future__ import annotations

import numpy as np
import pytest

from drake_ferl.config import DEFAULT_SDF


@pytest.fixture(scope="session")
def robot():
    from drake_ferl.robot import load_robot

    return load_robot(DEFAULT_SDF)


@pytest.fixture(scope="session")
def sdf_plant():
    """The robot alone in a continuous MultibodyPlant, parsed by Drake from the SDF."""
    from pydrake.multibody.plant import MultibodyPlant

    from drake_ferl.robot import add_robot

    plant = MultibodyPlant(time_step=0.0)
    model = add_robot(plant, DEFAULT_SDF)
    plant.Finalize()
    return plant, model


@pytest.fixture
def rng():
    return np.random.default_rng(12345)
