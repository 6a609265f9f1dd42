"""Pneumatic actuator of the active mount: 3/2 solenoid valve, ISO 6358 flow, air chamber.

Model (DESIGN.md Sec. 4; the paper gives no actuator model, this one is built from the
practice of production pneumatic mounts). All quantities are SI; pressures are ABSOLUTE,
in Pa.

Valve
    A 3/2 valve connects the air chamber either to a vacuum tank at ``p_vac`` or to the
    atmosphere at ``p_atm``. Its position ``s in [0, 1]`` follows the command
    ``u in [0, 1]`` with a first-order lag of time constant ``tau_v`` (s) and an optional
    dead time. Position ``s`` gives the sonic conductance ``s C`` to vacuum and ``(1 - s) C``
    to atmosphere (``C`` in m^3/(s Pa)); an on/off valve is the same with ``u in {0, 1}``.

Flow (ISO 6358)
    Mass flow (kg/s) through a path of conductance ``C`` from the higher pressure ``p_hi`` to
    the lower ``p_lo``::

        mdot = C rho_0 p_hi phi(r),    r = p_lo / p_hi
        phi(r) = 1                                   r <= b        (choked)
               = sqrt(1 - ((r - b) / (1 - b))^2)      b < r <= r0   (subsonic)
               = phi(r0) (1 - r) / (1 - r0)           r0 < r <= 1   (laminar end)

    with ``r0 = 1 - r_lin``. The linear piece keeps the slope d mdot / d p finite as the
    pressure difference vanishes (the pure ISO form has an infinite slope there, which makes
    the chamber ODE non-Lipschitz at equilibrium); ``phi`` is continuous everywhere and
    ``phi(1) = 0``.

Chamber
    Polytropic air chamber of CONSTANT volume ``V_a`` (m^3)::

        dp_a/dt = (n R T / V_a) (mdot_atm->chamber - mdot_chamber->vac)

    The volume term ``-(n p_a / V_a) dV_a/dt`` of DESIGN.md Sec. 4 is left out on purpose:
    the air spring of the chamber about the operating point is lumped into the mount's
    ``k_2`` (the compliance seen by slug 2), so the actuator only supplies the force
    ``F_air = A_a (p_atm - p_a)`` (N, positive when the chamber is below atmosphere) that
    enters paper Eq. (5). Keeping the volume term as well would count that stiffness twice.

Time stepping
    Over one step ``dt`` the command is held. The valve is advanced by the exact solution of
    its lag (:func:`valve_step`), then the chamber by backward Euler with the new valve
    position (:func:`chamber_step`). The chamber rate ``g(p)`` is non-increasing in ``p``
    with ``g(p_atm) <= 0 <= g(p_vac)``, so the implicit equation has exactly one root and it
    lies in ``[p_vac, p_atm]``: the pressure stays within its physical bounds for ANY step
    size, however large (explicit schemes overshoot once ``dt`` exceeds the chamber's fast
    time constant near equilibrium, about 1 ms with the shipped constants).

Every function takes scalars or NumPy arrays of ``N`` independent actuators and broadcasts.
:class:`PneumaticActuator` bundles the state ``(p_a, s)``, the time step and the dead time.
"""

from __future__ import annotations

import functools
import math
from typing import Any, NamedTuple

import numpy as np
from numba import njit

from .errors import ConfigError
from .params import ActuatorParams

__all__ = [
    "iso6358_flow",
    "iso6358_flow_partials",
    "valve_conductances",
    "chamber_pressure_rate",
    "chamber_pressure_rate_slope",
    "air_force",
    "valve_step",
    "chamber_step",
    "PneumaticActuator",
]


# --------------------------------------------------------------------------- flow


def _phi_and_slope(r: np.ndarray, b: Any, r_lin: Any) -> tuple[np.ndarray, np.ndarray]:
    """ISO 6358 flow function ``phi(r)`` and its derivative ``phi'(r)`` for ``0 <= r <= 1``.

    At the kink ``r = r0`` the one-sided derivative from the linear piece is returned.
    """
    if np.ndim(b) == 0 and np.ndim(r_lin) == 0:  # the usual case: plain float constants
        b, r0 = float(b), 1.0 - float(r_lin)
        x0 = min(max((r0 - b) / (1.0 - b), 0.0), 1.0)
        phi_r0 = math.sqrt(max(1.0 - x0 * x0, 0.0))
    else:
        b = np.asarray(b, dtype=float)
        r0 = 1.0 - np.asarray(r_lin, dtype=float)
        x0 = np.minimum(np.maximum((r0 - b) / (1.0 - b), 0.0), 1.0)
        phi_r0 = np.sqrt(np.maximum(1.0 - x0 * x0, 0.0))
    one_b = 1.0 - b
    # Subsonic/choked core, evaluated at min(r, r0) so the root below stays positive.
    x = np.minimum(np.maximum((np.minimum(r, r0) - b) / one_b, 0.0), 1.0)
    root = np.sqrt(np.maximum(1.0 - x * x, 1e-300))
    # d/dr sqrt(1 - x^2) = -x / ((1 - b) sqrt(1 - x^2)); zero in the choked range (x = 0).
    slope_c = -x / (one_b * root)
    lin = r > r0
    lin_slope = -phi_r0 / (1.0 - r0)
    phi = np.where(lin, lin_slope * (r - 1.0), root)
    slope = np.where(lin, lin_slope, slope_c)
    return phi, slope


def iso6358_flow_partials(
    p_up: Any, p_dn: Any, C: Any, b: Any, rho_0: Any, r_lin: Any = 1e-3
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """ISO 6358 mass flow and its partial derivatives.

    Returns:
        ``(mdot, dmdot/dp_up, dmdot/dp_dn)``; ``mdot`` as in :func:`iso6358_flow` (kg/s),
        the derivatives in kg/(s Pa). At the kink ``r = r0`` the derivative of the linear
        piece is returned.
    """
    p_up = np.asarray(p_up, dtype=float)
    p_dn = np.asarray(p_dn, dtype=float)
    forward = p_up >= p_dn
    p_hi = np.maximum(p_up, p_dn)
    p_lo = np.minimum(p_up, p_dn)
    positive = p_hi > 0.0
    # r = p_lo / p_hi in [0, 1]; no flow (r = 1) when both pressures are zero or negative.
    r = np.where(positive, np.maximum(p_lo, 0.0) / np.where(positive, p_hi, 1.0), 1.0)
    phi, dphi = _phi_and_slope(r, b, r_lin)
    k = C * rho_0 if np.ndim(C) == 0 and np.ndim(rho_0) == 0 else np.asarray(C) * np.asarray(rho_0)
    f = k * p_hi * phi  # flow magnitude F(p_hi, p_lo)
    df_dhi = k * (phi - r * dphi)  # dF/dp_hi
    df_dlo = k * dphi  # dF/dp_lo
    mdot = np.where(forward, f, -f)
    d_up = np.where(forward, df_dhi, -df_dlo)
    d_dn = np.where(forward, df_dlo, -df_dhi)
    return mdot, d_up, d_dn


def iso6358_flow(
    p_up: Any, p_dn: Any, C: Any, b: Any, rho_0: Any, r_lin: Any = 1e-3
) -> np.ndarray:
    """Mass flow (kg/s) through an ISO 6358 restriction, signed.

    Arguments:
        p_up, p_dn: absolute pressures (Pa) on the nominal upstream / downstream side.
        C: sonic conductance (m^3/(s Pa)); may be an array (the valve scales it).
        b: critical pressure ratio (1).
        rho_0: reference density (kg/m^3).
        r_lin: pressure-difference fraction below which the flow is linear, ``r0 = 1 - r_lin``.

    Returns:
        ``C rho_0 p_hi phi(p_lo / p_hi)``, positive when air flows from ``p_up`` to ``p_dn``
        and negative (the swapped flow, negated) when ``p_dn > p_up``. Continuous in both
        pressures, zero when they are equal. Broadcasts over all arguments.
    """
    return iso6358_flow_partials(p_up, p_dn, C, b, rho_0, r_lin)[0]


def valve_conductances(s: Any, C: Any) -> tuple[np.ndarray, np.ndarray]:
    """Conductances ``(C_vac, C_atm) = (s C, (1 - s) C)`` of the two valve paths.

    ``s`` is the valve position; it is clipped to ``[0, 1]`` (the spool's end stops), so a
    conductance is never negative.
    """
    s = np.minimum(np.maximum(np.asarray(s, dtype=float), 0.0), 1.0)
    C = C if np.ndim(C) == 0 else np.asarray(C, dtype=float)
    return s * C, (1.0 - s) * C


def _flows(p_a: Any, s: Any, params: ActuatorParams):
    """Inflow from atmosphere and outflow to vacuum (kg/s) with their d/dp_a."""
    c_vac, c_atm = valve_conductances(s, params.C)
    m_in, _, dm_in = iso6358_flow_partials(
        params.p_atm, p_a, c_atm, params.b, params.rho_0, params.r_lin
    )
    m_out, dm_out, _ = iso6358_flow_partials(
        p_a, params.p_vac, c_vac, params.b, params.rho_0, params.r_lin
    )
    return m_in, m_out, dm_in, dm_out


def _rate_and_slope(p_a: Any, s: Any, params: ActuatorParams):
    m_in, m_out, dm_in, dm_out = _flows(p_a, s, params)
    gain = params.n * params.R * params.T / params.V_a
    return gain * (m_in - m_out), gain * (dm_in - dm_out)


class _Consts(NamedTuple):
    """Per-parameter-set constants of the in-band (``p_vac <= p_a <= p_atm``) fast path."""

    p_atm: float
    p_vac: float
    C: float
    rho_0: float
    b: float
    one_b: float
    r0: float
    lin_slope: float  # slope of phi on the linear piece, -phi(r0) / (1 - r0)
    gain: float  # n R T / V_a


@functools.lru_cache(maxsize=64)
def _consts(params: ActuatorParams) -> _Consts:
    b, r0 = params.b, 1.0 - params.r_lin
    x0 = min(max((r0 - b) / (1.0 - b), 0.0), 1.0)
    phi_r0 = math.sqrt(max(1.0 - x0 * x0, 0.0))
    return _Consts(
        params.p_atm, params.p_vac, params.C, params.rho_0, b, 1.0 - b, r0,
        -phi_r0 / (1.0 - r0), params.n * params.R * params.T / params.V_a,
    )


def _rate_and_slope_inband(p: np.ndarray, s: np.ndarray, k: _Consts):
    """``g`` and ``g'`` for ``p_vac <= p <= p_atm`` (both paths flow forward), vectorised.

    Same arithmetic as the general path, with the known flow directions built in: the
    atmosphere path has ``p_hi = p_atm, p_lo = p``, the vacuum path ``p_hi = p, p_lo = p_vac``.
    """
    s = np.minimum(np.maximum(s, 0.0), 1.0)
    ka = ((1.0 - s) * k.C) * k.rho_0
    kv = (s * k.C) * k.rho_0
    phi_a, dphi_a = _phi_inband(p / k.p_atm, k)
    r_v = k.p_vac / p
    phi_v, dphi_v = _phi_inband(r_v, k)
    m_in = ka * k.p_atm * phi_a
    m_out = kv * p * phi_v
    return k.gain * (m_in - m_out), k.gain * (ka * dphi_a - kv * (phi_v - r_v * dphi_v))


def _phi_inband(r: np.ndarray, k: _Consts):
    x = np.minimum(np.maximum((np.minimum(r, k.r0) - k.b) / k.one_b, 0.0), 1.0)
    root = np.sqrt(np.maximum(1.0 - x * x, 1e-300))
    lin = r > k.r0
    return (
        np.where(lin, k.lin_slope * (r - 1.0), root),
        np.where(lin, k.lin_slope, -x / (k.one_b * root)),
    )


@njit(cache=True)
def _phi_scalar(r: float, k: _Consts) -> tuple[float, float]:
    if r > k.r0:
        return k.lin_slope * (r - 1.0), k.lin_slope
    x = min(max((r - k.b) / k.one_b, 0.0), 1.0)
    root = math.sqrt(max(1.0 - x * x, 1e-300))
    return root, -x / (k.one_b * root)


@njit(cache=True)
def _rate_and_slope_scalar(p: float, s: float, k: _Consts) -> tuple[float, float]:
    """Plain-float twin of :func:`_rate_and_slope_inband` (same operations, same order)."""
    s = min(max(s, 0.0), 1.0)
    ka = ((1.0 - s) * k.C) * k.rho_0
    kv = (s * k.C) * k.rho_0
    phi_a, dphi_a = _phi_scalar(p / k.p_atm, k)
    r_v = k.p_vac / p
    phi_v, dphi_v = _phi_scalar(r_v, k)
    m_in = ka * k.p_atm * phi_a
    m_out = kv * p * phi_v
    return k.gain * (m_in - m_out), k.gain * (ka * dphi_a - kv * (phi_v - r_v * dphi_v))


def chamber_pressure_rate(p_a: Any, s: Any, params: ActuatorParams) -> np.ndarray:
    """Chamber pressure rate ``dp_a/dt`` (Pa/s) at pressure ``p_a`` (Pa) and valve position ``s``.

    ``(n R T / V_a) (mdot_atm->chamber - mdot_chamber->vac)`` with CONSTANT chamber volume:
    the chamber's air-spring stiffness about the operating point is lumped into the mount's
    ``k_2``, so the actuator only supplies ``F_air`` (see the module docstring). Non-increasing
    in ``p_a``; ``>= 0`` at ``p_vac`` and ``<= 0`` at ``p_atm``.
    """
    return _rate_and_slope(p_a, s, params)[0]


def chamber_pressure_rate_slope(p_a: Any, s: Any, params: ActuatorParams) -> np.ndarray:
    """``d(dp_a/dt)/dp_a`` (1/s), analytic; always ``<= 0``. Useful for linearisation."""
    return _rate_and_slope(p_a, s, params)[1]


def air_force(p_a: Any, params: ActuatorParams) -> np.ndarray:
    """Force on slug 2, ``F_air = A_a (p_atm - p_a)`` in N (positive below atmosphere)."""
    return params.A_a * (params.p_atm - np.asarray(p_a, dtype=float))


# --------------------------------------------------------------------------- stepping


def _check_dt(dt: Any, name: str = "dt") -> float:
    try:
        value = float(dt)
    except (TypeError, ValueError):
        raise ConfigError(f"{name}: got {dt!r}, expected a positive finite time step (s)") from None
    if not (math.isfinite(value) and value > 0.0):
        raise ConfigError(f"{name}: got {dt!r}, expected a positive finite time step (s)")
    return value


def _check_finite(name: str, value: Any) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(arr)):
        bad = arr[~np.isfinite(arr)].flat[0] if arr.ndim else float(arr)
        where = ""
        if arr.ndim:
            idx = tuple(int(i[0]) for i in np.nonzero(~np.isfinite(arr)))
            where = f" at index {idx if len(idx) > 1 else idx[0]}"
        raise ValueError(f"{name}: got non-finite value {bad!r}{where}, expected finite numbers")
    return arr


def valve_step(s: Any, u: Any, dt: float, tau_v: float) -> np.ndarray:
    """Valve position after ``dt`` with the command ``u`` held: the exact first-order lag.

    ``s + (u - s)(1 - exp(-dt / tau_v))``, with ``u`` clipped to ``[0, 1]`` first. Exact for
    any ``dt``; stays in ``[0, 1]`` when ``s`` does.

    Raises:
        ConfigError: ``dt`` or ``tau_v`` not positive finite.
        ValueError: ``u`` not finite.
    """
    dt = _check_dt(dt)
    tau_v = _check_dt(tau_v, "tau_v")
    u = np.clip(_check_finite("u", u), 0.0, 1.0)
    s = np.asarray(s, dtype=float)
    return s + (u - s) * (-math.expm1(-dt / tau_v))


def chamber_step(
    p_a: Any,
    s_next: Any,
    dt: float,
    params: ActuatorParams,
    *,
    tol: float = 1e-9,
    max_iter: int = 50,
) -> np.ndarray:
    """Chamber pressure after ``dt`` by backward Euler with the valve position ``s_next``.

    Solves ``h(p) = p - p_a - dt g(p) = 0`` with ``g = chamber_pressure_rate(., s_next)``.
    Since ``g`` is non-increasing, ``h' = 1 - dt g' >= 1`` and the root is unique; with
    ``g(p_vac) >= 0 >= g(p_atm)`` it lies in ``[p_vac, p_atm]`` whenever ``p_a`` does. So the
    pressure bound holds for ANY step size. The root is found by a vectorised safeguarded
    Newton iteration: analytic Newton steps, a bisection of the bracket (initially
    ``[p_vac, p_atm]``, shrunk with every evaluation) whenever a Newton step leaves it, until
    ``|h| < tol p_atm`` or a Newton step below ``tol p_atm`` (its residual is of the order
    of the step squared) for every element, or ``max_iter`` iterations. Only the iterations are
    a Python loop; the ``N`` elements are handled by NumPy. While the pressure is in
    ``[p_vac, p_atm]`` both flow directions are known and a lean form of
    :func:`chamber_pressure_rate` is used; scalar input runs the same iteration on plain
    floats (same operations in the same order, so scalar and batch results agree bit for
    bit), which is about ten times faster than NumPy on 0-d arrays.

    If ``p_a`` itself lies outside ``[p_vac, p_atm]`` (only possible when a caller starts it
    there), the bracket is widened to include it and the result is kept in that bracket; it
    then moves monotonically toward the physical range.

    Returns:
        the new pressure (Pa), broadcast shape of ``p_a`` and ``s_next``.
    """
    dt = _check_dt(dt)
    p0 = _check_finite("p_a", p_a)
    s = _check_finite("s_next", s_next)
    k = _consts(params)
    atol = tol * params.p_atm
    if p0.ndim == 0 and s.ndim == 0 and params.p_vac <= p0 <= params.p_atm:
        return np.float64(_chamber_step_scalar(float(p0), float(s), dt, k, atol, max_iter))
    shape = np.broadcast_shapes(p0.shape, s.shape)
    p0 = np.array(np.broadcast_to(p0, shape), dtype=float)
    s = np.broadcast_to(s, shape)
    lo0 = np.minimum(params.p_vac, p0)
    hi0 = np.maximum(params.p_atm, p0)
    in_band = bool(np.all((p0 >= params.p_vac) & (p0 <= params.p_atm)))
    lo, hi = lo0.copy(), hi0.copy()
    p = p0.copy()
    finished = np.zeros(shape, dtype=bool)
    for _ in range(max_iter):
        if in_band:  # every iterate stays inside [lo, hi], a subset of [p_vac, p_atm]
            g, dg = _rate_and_slope_inband(p, s, k)
        else:
            g, dg = _rate_and_slope(p, s, params)
        h = p - p0 - dt * g
        done = finished | (np.abs(h) < atol)
        if done.all():
            break
        hi = np.where(h > 0.0, p, hi)
        lo = np.where(h < 0.0, p, lo)
        p_newton = p - h / (1.0 - dt * dg)
        inside = (p_newton > lo) & (p_newton < hi)
        # As the scalar iteration: a Newton step below atol ends the element's iteration.
        small = inside & (np.abs(p_newton - p) < atol)
        p = np.where(done, p, np.where(inside, p_newton, 0.5 * (lo + hi)))
        finished = done | small
    return np.minimum(np.maximum(p, lo0), hi0)


@njit(cache=True)
def _chamber_step_scalar(
    p0: float, s: float, dt: float, k: _Consts, atol: float, max_iter: int
) -> float:
    """Scalar twin of the vectorised iteration in :func:`chamber_step`, compiled: the
    environment's step kernel calls it for every actuator at every simulation step."""
    lo, hi = k.p_vac, k.p_atm
    p = p0
    for _ in range(max_iter):
        g, dg = _rate_and_slope_scalar(p, s, k)
        h = p - p0 - dt * g
        if abs(h) < atol:
            break
        if h > 0.0:
            hi = p
        elif h < 0.0:
            lo = p
        p_newton = p - h / (1.0 - dt * dg)
        if lo < p_newton < hi:
            if abs(p_newton - p) < atol:
                # Converged: |h| <= |step| (h' >= 1), and Newton leaves a residual of order
                # step^2, far below atol; no need to evaluate the rate once more.
                p = p_newton
                break
            p = p_newton
        else:
            p = 0.5 * (lo + hi)
    return min(max(p, k.p_vac), k.p_atm)


# --------------------------------------------------------------------------- class


class PneumaticActuator:
    """State ``(p_a, s)`` of one actuator (``n=None``) or a batch of ``n`` independent ones.

    Arguments:
        params: actuator parameters.
        dt: time step (s), positive finite.
        n: ``None`` for scalar state, else the batch size (state arrays of shape ``(n,)``).

    The valve dead time ``params.dead_time`` is rounded to ``k = round(dead_time / dt)``
    whole steps; commands pass through a ring buffer of ``k`` entries initially filled with 0
    (valve to atmosphere), so the command given at step ``i`` reaches the valve at step
    ``i + k``.

    Raises:
        ConfigError: bad ``dt`` or ``n``.
    """

    def __init__(self, params: ActuatorParams, dt: float, n: int | None = None) -> None:
        self.params = params
        self.dt = _check_dt(dt)
        if n is not None:
            if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
                raise ConfigError(f"n: got {n!r}, expected None or a positive integer")
            n = int(n)
        self.n = n
        self._shape: tuple[int, ...] = () if n is None else (n,)
        self.delay_steps = int(round(params.dead_time / self.dt))
        self._decay = -math.expm1(-self.dt / params.tau_v)
        self.reset()

    # -- state
    def reset(self, p_a: Any = None, s: Any = None) -> None:
        """Set the state (default ``p_a = p_atm``, ``s = 0``) and clear the dead-time buffer.

        Raises:
            ValueError: values not finite, not broadcastable to the state shape, ``p_a``
                outside ``[p_vac, p_atm]`` or ``s`` outside ``[0, 1]``.
        """
        pr = self.params
        p_a = pr.p_atm if p_a is None else p_a
        s = 0.0 if s is None else s
        p_arr = self._as_state("p_a", p_a)
        s_arr = self._as_state("s", s)
        if np.any((p_arr < pr.p_vac) | (p_arr > pr.p_atm)):
            raise ValueError(
                f"p_a: got {p_a!r}, expected pressures within [p_vac, p_atm] = "
                f"[{pr.p_vac!r}, {pr.p_atm!r}] (Pa)"
            )
        if np.any((s_arr < 0.0) | (s_arr > 1.0)):
            raise ValueError(f"s: got {s!r}, expected valve positions within [0, 1]")
        self._p = p_arr
        self._s = s_arr
        self._buf = np.zeros((self.delay_steps,) + self._shape)
        self._head = 0

    def _as_state(self, name: str, value: Any) -> np.ndarray:
        arr = _check_finite(name, value)
        try:
            return np.array(np.broadcast_to(arr, self._shape), dtype=float)
        except ValueError:
            raise ValueError(
                f"{name}: got shape {arr.shape}, expected a scalar"
                + ("" if self.n is None else f" or shape ({self.n},)")
            ) from None

    def _out(self, arr: np.ndarray):
        return float(arr) if self.n is None else arr.copy()

    @property
    def p_a(self):
        """Chamber pressure (Pa, absolute)."""
        return self._out(self._p)

    @property
    def s(self):
        """Valve position in [0, 1] (1 = fully open to vacuum)."""
        return self._out(self._s)

    @property
    def force(self):
        """Air force on slug 2, ``A_a (p_atm - p_a)`` (N)."""
        return self._out(air_force(self._p, self.params))

    # -- stepping
    def step(self, u: Any):
        """Advance one ``dt`` with command ``u`` (clipped to [0, 1]); return the new ``p_a``.

        The (delayed) command is held over the step: the valve moves by its exact lag, then
        the chamber by backward Euler with the new valve position.

        Raises:
            ValueError: ``u`` not finite or of the wrong shape.
        """
        u = self._as_state("u", u)
        self._advance(u)
        return self._out(self._p)

    def _advance(self, u: np.ndarray) -> None:
        if self.delay_steps:
            u_now = self._buf[self._head].copy()
            self._buf[self._head] = u
            self._head = (self._head + 1) % self.delay_steps
            u = u_now
        u = np.clip(u, 0.0, 1.0)
        self._s = self._s + (u - self._s) * self._decay
        self._p = chamber_step(self._p, self._s, self.dt, self.params)

    def simulate(self, u_seq: Any) -> tuple[np.ndarray, np.ndarray]:
        """Run ``T`` steps from the current state (no reset).

        Arguments:
            u_seq: commands, shape ``(T,)`` for a scalar actuator, ``(T, n)`` for a batch
                (shape ``(T,)`` on a batch applies the same command to all).

        Returns:
            ``(p_a, s)`` after each step, each of shape ``(T,)`` or ``(T, n)``.

        Raises:
            ValueError: a command not finite, or the wrong shape.
        """
        u_seq = _check_finite("u_seq", u_seq)
        if u_seq.ndim == 0:
            raise ValueError("u_seq: got a scalar, expected a sequence of commands, shape (T,)")
        T = u_seq.shape[0]
        if u_seq.ndim == 1 and self.n is not None:
            u_seq = u_seq[:, None]  # one command for the whole batch
        if u_seq.shape[1:] != self._shape and not (self.n is not None and u_seq.shape[1:] == (1,)):
            raise ValueError(
                f"u_seq: got shape {u_seq.shape}, expected (T,)"
                + ("" if self.n is None else f" or (T, {self.n})")
            )
        u_seq = np.broadcast_to(u_seq, (T,) + self._shape)
        p_out = np.empty((T,) + self._shape)
        s_out = np.empty((T,) + self._shape)
        for i in range(T):
            self._advance(np.array(u_seq[i], dtype=float))
            p_out[i] = self._p
            s_out[i] = self._s
        return p_out, s_out

    def __repr__(self) -> str:
        batch = "" if self.n is None else f", n={self.n}"
        return f"PneumaticActuator(dt={self.dt!r}{batch}, delay_steps={self.delay_steps})"
