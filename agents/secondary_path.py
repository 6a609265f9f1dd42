"""The secondary path: from the valve command's 2nd-order content to the force's.

Model-based controllers need ``S(f2)``, the complex gain from a sinusoidal valve command
``u = u0 + Re(W e^{j phase})``-style modulation at the 2nd engine order to the transmitted
force at that order. It is measured on the identified model (the env's own default plant,
not the true one) with the actuator linearised about ``u0`` by small modulations: three
short runs per frequency (constant ``u0``, ``+ d sin``, ``+ d cos``) and a Fourier fit over
whole cycles. The complex amplitude convention is :func:`agents.signals.order_amplitude`'s
(``a + j b`` for ``a sin + b cos``), in which an LTI path multiplies amplitudes.
"""

from __future__ import annotations

import functools

import numpy as np

from mount_env.scenarios import ScenarioParams, load_scenario

from .base import Controller, engine_order, u_to_action
from .rollout import run_episode
from .signals import order_amplitude

__all__ = ["fixed_rpm_scenario", "secondary_path", "SETTLE"]

SETTLE = 0.3  # s left out of each fit: the chamber's mean pressure settles after t = 0


@functools.cache
def fixed_rpm_scenario(base: str, rpm: float) -> ScenarioParams:
    """A scenario like ``base`` at a constant ``rpm`` (no drift, no run-up, no road)."""
    return load_scenario(base)[1].at_fixed_rpm(rpm)


class _Probe(Controller):
    """Constant ``u0`` plus ``d`` times sin or cos of ``order`` times the (half-step-ahead)
    engine phase."""

    name = "probe"

    def __init__(self, u0: float, d: float, kind: str, order: int = 1):
        self.u0, self.d, self.kind, self.order = u0, d, kind, order

    def reset(self, env, info):
        self.dt = 1.0 / env.control_rate

    def act(self, obs, info):
        ph, _ = engine_order(obs, self.dt)
        m = {"const": 0.0, "sin": np.sin(self.order * ph), "cos": np.cos(self.order * ph)}[self.kind]
        return u_to_action(self.u0 + self.d * m)


@functools.cache
def secondary_path(
    f2: float, u0: float = 0.5, d: float = 0.05, base: str = "idle", order: int = 1, **env_kwargs
) -> complex:
    """``S`` [N per unit of u] at ``order`` times the 2nd-order frequency ``f2`` [Hz]: force
    per valve-command amplitude at that harmonic of the 2nd-order phase (``order=2``: the
    4th engine order)."""
    scenario = fixed_rpm_scenario(base, 30.0 * f2)
    amps = {}
    for kind in ("const", "sin", "cos"):
        ep = run_episode(_Probe(u0, d, kind, order), seed=0, scenario=scenario, **dict(env_kwargs))
        skip = int(np.searchsorted(ep.t, SETTLE))
        amps[kind] = order_amplitude(ep.F_T[skip:], ep.phase[skip:], order)
    S_sin = (amps["sin"] - amps["const"]) / d
    S_cos = (amps["cos"] - amps["const"]) / d  # ideally j * S_sin
    return complex(0.5 * (S_sin + S_cos / 1j))
