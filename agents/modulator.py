"""Sigma-delta modulation: a continuous valve command played by the on/off valve.

A production solenoid valve is open or shut. Phase switching (:mod:`agents.phase`) gives it
one pulse per engine period, whose harmonics the mount passes on. Switching at the control
rate instead, a first-order sigma-delta modulator (error feedback) makes the on/off valve
follow a continuous command ``u`` in [0, 1]:

    v = u + e,   y = 1 if v >= 1/2 else 0,   e <- v - y

The running sum of ``y`` never strays from the running sum of ``u`` by more than one step's
worth (``|e| <= 1/2``), so the valve's low-frequency content is the command's, and the
quantisation error is pushed towards half the control rate (the error's spectrum is
``|1 - z^-1|`` shaped), where the valve's lag (``tau_v``), the chamber and the mount filter
it. So any continuous controller runs on the on/off valve: :class:`OnOffController` wraps
one. The cost is switching: FxLMS through the modulator switches the valve about 600 times
a second at 1 kHz (measured on ``idle``, ``runup`` and ``road``), against 2 pulses per engine
period for phase switching; forcing each state to be held for 2 control steps halves that
and loses 3-8 dB (docs/control.md, "FxLMS on the on/off valve").

=================== =============================================================
name                what it is
=================== =============================================================
:class:`SigmaDelta` the modulator's state and step, one per env
OnOffController     a continuous-valve controller played through it on
                    ``mount_env/HydroMountOnOff-v0`` (``fxlms-onoff`` in the benchmark)
=================== =============================================================
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .base import Controller

__all__ = ["OnOffController", "SigmaDelta"]


class SigmaDelta:
    """First-order sigma-delta modulator of a command in [0, 1] into 0/1 (module docstring).

    ``reset()`` at each episode start; ``step(u)`` the valve state for command ``u`` (clipped
    to [0, 1]; a non-finite command is a ValueError, since it would poison the error)."""

    def __init__(self) -> None:
        self.error = 0.0

    def reset(self) -> None:
        self.error = 0.0

    def step_action(self, action: Any) -> int:
        """:meth:`step` for a continuous env's action ``2u - 1`` (its first component)."""
        return self.step((float(np.asarray(action).reshape(-1)[0]) + 1.0) / 2.0)

    def step(self, u: float) -> int:
        u = float(u)
        if not np.isfinite(u):
            raise ValueError(f"SigmaDelta: got the command {u!r}, expected a finite number in [0, 1]")
        v = min(max(u, 0.0), 1.0) + self.error
        y = 1 if v >= 0.5 else 0
        self.error = v - y
        return y


class OnOffController(Controller):
    """A continuous-valve controller (its action ``2u - 1``) on the on/off valve, through
    :class:`SigmaDelta`.

    Arguments:
        inner: the continuous controller; it is reset with the on/off env (it reads the
            model, the rates and the observation rows, which are the continuous env's) and
            its name gains ``-onoff``.
    """

    env_id = "mount_env/HydroMountOnOff-v0"

    def __init__(self, inner: Controller) -> None:
        self.inner = inner
        self.name = f"{inner.name}-onoff"
        self.modulator = SigmaDelta()

    def reset(self, env: Any, info: dict[str, Any]) -> None:
        self.inner.reset(env, info)
        self.modulator.reset()

    def act(self, obs: np.ndarray, info: dict[str, Any]) -> int:
        return self.modulator.step_action(self.inner.act(obs, info))
