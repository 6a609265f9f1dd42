"""The mount and its actuator as python-control systems, for control design.

:func:`tf_A`, :func:`tf_B` and :func:`ss_mount` are the linear mount of
:mod:`mount_env.model` (paper Eqs. 1-9; ``F_T = A X + B F_air``, the sign of ``B`` as in
docs/model.md). :func:`tf_valve_force` is the small-signal path from the valve command ``u``
to the transmitted force ``F_T`` about a constant mean command ``u0``, the path the
model-based controllers measure on the environment (:mod:`agents.secondary_path`)::

    u --[valve lag 1/(tau_v s + 1)]--> valve position --[chamber]--> F_air --[B(s)]--> F_T
         (and the dead time e^{-T s} as a Pade approximation, when the actuator has one)

The chamber is the nonlinear ``dp_a/dt = g(p_a, s)`` of :mod:`mount_env.actuator`,
linearised about its equilibrium at the valve position ``s0 = u0`` (the pressure ``p0`` at
which ``g(p0, u0) = 0``)::

    d(dp_a)/dt = g_p dp_a + g_s ds,    g_p = dg/dp_a (p0, u0) < 0,    g_s = dg/ds (p0, u0) < 0
    F_air = A_a (p_atm - p_a)   ->   dF_air / ds = -A_a g_s / (s - g_p)

``g`` is linear in the valve position (conductances ``s C`` and ``(1 - s) C``), so
``g_s = g(p0, 1) - g(p0, 0)`` exactly. The chamber's time constant about ``u0`` is
``-1 / g_p``.

python-control is the optional ``[control]`` extra (``pip install 'mount-env[control]'``),
imported only when a system is built.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Any

from scipy.optimize import brentq

from .actuator import air_force, chamber_pressure_rate, chamber_pressure_rate_slope
from .model import LinearMount, coefficients
from .params import ActuatorParams, MountParams
from .validation import check_value, integer, name, number

__all__ = [
    "ValveOperatingPoint",
    "valve_operating_point",
    "tf_A",
    "tf_B",
    "ss_mount",
    "tf_valve_lag",
    "tf_chamber",
    "tf_valve_force",
]

_SOURCE = "mount_env.linear_systems"
_MOUNT = name("mount file, shipped mount name or MountParams", objects=(MountParams,))
_ACTUATOR = name("actuator file, shipped actuator name or ActuatorParams", objects=(ActuatorParams,))
_U0 = number("1", "mean valve command of the operating point", low=0.0, high=1.0, low_open=True, high_open=True)
_PADE = integer("1", "order of the Pade approximation of the valve dead time", low=1, high=10, optional=True)


def _control() -> Any:
    """The python-control module, or an ImportError that names the extra to install."""
    try:
        import control
    except ImportError as exc:
        raise ImportError(
            "mount_env.linear_systems needs python-control, the optional [control] extra: "
            "pip install 'mount-env[control]' (or pip install control)"
        ) from exc
    return control


def _mount(mount: Any) -> MountParams:
    mount = check_value(_SOURCE, "mount", mount, _MOUNT)
    return mount if isinstance(mount, MountParams) else MountParams.from_yaml(mount)


def _actuator(actuator: Any) -> ActuatorParams:
    actuator = check_value(_SOURCE, "actuator", actuator, _ACTUATOR)
    return actuator if isinstance(actuator, ActuatorParams) else ActuatorParams.from_yaml(actuator)


# --------------------------------------------------------------------------- mount


def tf_A(mount: MountParams | str | os.PathLike = "identified") -> Any:
    """``A(s)``: displacement ``x`` [m] -> transmitted force ``F_T`` [N], a
    ``control.TransferFunction`` with the coefficients of paper Eqs. (7) and (9)
    (:func:`mount_env.model.coefficients`); its frequency response is the dynamic stiffness and
    loss angle of ``mount-env stiffness`` (:func:`mount_env.model.dynamic_stiffness`).

    Arguments:
        mount: a :class:`~mount_env.params.MountParams`, a shipped mount name or a mount file
            (default the identified mount the environments' observer knows).

    Raises:
        ConfigError: a bad ``mount``. ImportError: python-control missing.
    """
    ct = _control()
    c = coefficients(_mount(mount))
    num = [c["b0"], c["b1"], c["b2"], c["b3"], c["b4"]]
    return ct.tf(num, _denominator(c), inputs="x", outputs="F_T", name="A")


def tf_B(mount: MountParams | str | os.PathLike = "identified") -> Any:
    """``B(s)``: air force ``F_air`` on slug 2 [N] -> transmitted force ``F_T`` [N], Eqs. (8)
    and (9), with this package's sign (``B(0) > 0``, docs/model.md). Arguments as :func:`tf_A`."""
    ct = _control()
    c = coefficients(_mount(mount))
    return ct.tf([c["d0"], c["d1"], c["d2"]], _denominator(c), inputs="F_air", outputs="F_T", name="B")


def _denominator(c: dict[str, float]) -> list[float]:
    return [1.0, c["a1"], c["a2"], c["a3"], c["a4"]]


def ss_mount(mount: MountParams | str | os.PathLike = "identified") -> Any:
    """The mount's state space (:class:`mount_env.model.LinearMount`) as a ``control.StateSpace``:
    inputs ``x`` [m] and ``F_air`` [N], output ``F_T`` [N], states ``x_1, x_1', x_2, x_2'``
    (slug displacements [m] and velocities [m/s]). Arguments as :func:`tf_A`."""
    ct = _control()
    lm = LinearMount.from_params(_mount(mount))
    return ct.ss(lm.A, lm.B, lm.C, lm.D, inputs=["x", "F_air"], outputs=["F_T"],
                 states=["x_1", "x_1_dot", "x_2", "x_2_dot"], name="mount")


# --------------------------------------------------------------------------- actuator


@dataclass(frozen=True)
class ValveOperatingPoint:
    """The chamber's equilibrium at a constant valve command, and its linearisation there.

    Attributes:
        u0: the valve command (and, in steady state, the valve position) [1].
        p_a: the equilibrium chamber pressure, where ``dp_a/dt = 0`` [Pa, absolute].
        F_air: the air force there, ``A_a (p_atm - p_a)`` [N].
        rate_slope: ``g_p = d(dp_a/dt)/dp_a`` there [1/s], negative.
        rate_per_valve: ``g_s = d(dp_a/dt)/ds`` there [Pa/s per unit of valve position],
            negative (opening towards vacuum lowers the pressure).
        A_a: the actuator's area [m^2].
    """

    u0: float
    p_a: float
    F_air: float
    rate_slope: float
    rate_per_valve: float
    A_a: float

    @property
    def tau_chamber(self) -> float:
        """The chamber's time constant about the operating point, ``-1 / g_p`` [s]."""
        return -1.0 / self.rate_slope

    @property
    def static_gain(self) -> float:
        """``dF_air / ds`` at zero frequency, ``A_a g_s / g_p`` [N per unit of valve position]."""
        return self.A_a * self.rate_per_valve / self.rate_slope


def valve_operating_point(actuator: ActuatorParams | str | os.PathLike = "pneumatic",
                          u0: float = 0.5) -> ValveOperatingPoint:
    """The chamber's equilibrium at the constant command ``u0`` and its slopes there.

    Arguments:
        actuator: an :class:`~mount_env.params.ActuatorParams`, a shipped name or a file
            (default ``pneumatic``, the environments' actuator).
        u0: the mean valve command, strictly between 0 and 1 (at the end stops the valve
            position clips, and a small signal about them is not linear).

    Raises:
        ConfigError: a bad ``actuator`` or ``u0``, named.
    """
    a = _actuator(actuator)
    u0 = check_value(_SOURCE, "u0", u0, _U0)
    # g(p, u0) is non-increasing in p, >= 0 at p_vac and <= 0 at p_atm: one root in between.
    p0 = brentq(lambda p: float(chamber_pressure_rate(p, u0, a)), a.p_vac, a.p_atm, xtol=1e-9, rtol=1e-15)
    g_p = float(chamber_pressure_rate_slope(p0, u0, a))
    g_s = float(chamber_pressure_rate(p0, 1.0, a) - chamber_pressure_rate(p0, 0.0, a))  # g is linear in s
    return ValveOperatingPoint(u0, float(p0), float(air_force(p0, a)), g_p, g_s, float(a.A_a))


def tf_valve_lag(actuator: ActuatorParams | str | os.PathLike = "pneumatic") -> Any:
    """The valve's first-order lag ``1 / (tau_v s + 1)``: command ``u`` -> position ``s_v``
    (no dead time; :func:`tf_valve_force` adds it)."""
    ct = _control()
    a = _actuator(actuator)
    return ct.tf([1.0], [a.tau_v, 1.0], inputs="u", outputs="s_v", name="valve")


def tf_chamber(actuator: ActuatorParams | str | os.PathLike = "pneumatic", u0: float = 0.5) -> Any:
    """The chamber linearised about ``u0``: valve position ``s_v`` -> air force ``F_air`` [N],
    ``-A_a g_s / (s - g_p)`` (:func:`valve_operating_point`; arguments as there)."""
    ct = _control()
    op = valve_operating_point(actuator, u0)
    return ct.tf([-op.A_a * op.rate_per_valve], [1.0, -op.rate_slope], inputs="s_v", outputs="F_air",
                 name="chamber")


def tf_valve_force(
    mount: MountParams | str | os.PathLike = "identified",
    actuator: ActuatorParams | str | os.PathLike = "pneumatic",
    u0: float = 0.5,
    pade_order: int | None = 3,
) -> Any:
    """The linearised path from the valve command ``u`` [1] to ``F_T`` [N] about ``u0``:
    valve lag, then the dead time (if the actuator has one), the chamber, and ``B(s)``.

    This is the secondary path a model-based controller needs: at a frequency ``f`` its
    value ``H(j 2 pi f)`` is the complex force amplitude per unit of command amplitude that
    :func:`agents.secondary_path.secondary_path` measures on the environment (same
    convention: a command ``u0 + d sin(w t)`` gives ``|H| d sin(w t + arg H)``).

    Arguments:
        mount: as :func:`tf_A`.
        actuator: as :func:`valve_operating_point`.
        u0: the mean valve command, strictly between 0 and 1.
        pade_order: order of the Pade approximation of the actuator's ``dead_time`` (1 to 10),
            or None to leave the dead time out. Without a dead time it has no effect. (The
            environments round the dead time to whole simulation steps; this does not.)

    Raises:
        ConfigError: a bad argument, named. ImportError: python-control missing.
    """
    ct = _control()
    a = _actuator(actuator)
    pade_order = check_value(_SOURCE, "pade_order", pade_order, _PADE)
    H = tf_B(mount) * tf_chamber(a, u0) * tf_valve_lag(a)
    if pade_order is not None and a.dead_time > 0.0:
        H = H * ct.tf(*ct.pade(a.dead_time, pade_order))
    return ct.tf(H, inputs="u", outputs="F_T", name="valve_force")
