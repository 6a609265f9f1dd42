"""Fixtures shared by the test modules: the shipped nominal mount and actuator."""

from __future__ import annotations

import pytest

from mount_env.params import ActuatorParams, MountParams


@pytest.fixture(scope="session")
def mount() -> MountParams:
    """The nominal mount (configs/mount/nominal.yaml)."""
    return MountParams.from_yaml("nominal")


@pytest.fixture(scope="session")
def actuator() -> ActuatorParams:
    """The suggested pneumatic actuator (configs/actuator/pneumatic.yaml)."""
    return ActuatorParams.from_yaml("pneumatic")
