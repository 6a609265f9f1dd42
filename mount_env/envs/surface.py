"""What controllers may read of an environment, the same for the single and the batched env.

A mixin over an env that has ``config`` (its :class:`~mount_env.envs.config.EnvConfig`) and
``core`` (its :class:`~mount_env.envs.core.MountBatch`); controllers use these, never ``core``.
"""

from __future__ import annotations

from ..params import ActuatorParams, MountParams
from ..scenarios import ScenarioParams

__all__ = ["ControllerSurface"]


class ControllerSurface:
    """The model, the actuator and the rates of an env, read-only."""

    @property
    def model(self) -> MountParams:
        """The mount the observer knows (and model-based controllers design on): the ``model``
        argument, the shipped identified mount by default; never the plant's parameters."""
        return self.core.model_mount

    @property
    def actuator_params(self) -> ActuatorParams:
        """The actuator (its ``A_a`` and ``p_atm`` turn the measured pressure into a force)."""
        return self.core.actuator

    @property
    def control_rate(self) -> float:
        """Control (and sensor) rate, Hz."""
        return float(self.config.control_rate)

    @property
    def sim_rate(self) -> float:
        """Simulation rate, Hz: ``control_rate * sim_multiple``."""
        return float(self.config.control_rate * self.config.sim_multiple)

    @property
    def n_steps(self) -> int:
        """Control steps of the current episode (its scenario's duration at the control rate;
        the batched env: sub-env 0's)."""
        return int(self.core.n_ctrl)

    @property
    def scenario(self) -> ScenarioParams:
        """The scenario of the current episode (the batched env: sub-env 0's); with one
        scenario in the config, that one from construction on."""
        return self.core.scenario

    @property
    def scenario_name(self) -> str:
        """Its name (a shipped name, a file's stem, or ``custom`` for an object)."""
        return self.core.scenario_name
