"""Pneumatic actuator of the active mount: 3/2 solenoid valve, ISO 6358 flow, air chamber.

Model (docs/actuator.md; the paper gives no actuator model, this one is built from the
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

    The polytropic volume term ``-(n p_a / V_a) dV_a/dt`` is left out on purpose:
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

import dataclasses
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
    "FlowConsts",
    "flow_consts",
    "ActuatorConsts",
    "ActuatorState",
    "reset_actuator",
    "set_unit",
    "check_unit",
    "UNIT_FIELDS",
    "actuator_step",
    "PneumaticActuator",
]


# --------------------------------------------------------------------------- flow


class FlowConsts(NamedTuple):
    """Constants of one parameter set for the compiled chamber rate and its Newton solve."""

    p_atm: float  # Pa
    p_vac: float  # Pa
    C: float  # m^3/(s Pa)
    rho_0: float  # kg/m^3
    b: float  # critical pressure ratio
    one_b: float  # 1 - b
    r0: float  # start of the laminar end, 1 - r_lin
    lin_slope: float  # slope of phi on the linear piece, -phi(r0) / (1 - r0)
    gain: float  # n R T / V_a, Pa/kg


@functools.lru_cache(maxsize=64)
def flow_consts(params: ActuatorParams) -> FlowConsts:
    """The :class:`FlowConsts` of ``params`` (cached: parameter objects are frozen)."""
    b, r0 = params.b, 1.0 - params.r_lin
    x0 = min(max((r0 - b) / (1.0 - b), 0.0), 1.0)
    phi_r0 = math.sqrt(max(1.0 - x0 * x0, 0.0))
    return FlowConsts(
        params.p_atm, params.p_vac, params.C, params.rho_0, b, 1.0 - b, r0,
        -phi_r0 / (1.0 - r0), params.n * params.R * params.T / params.V_a,
    )


@njit(cache=True, inline="always")
def _phi(r: float, k: FlowConsts) -> tuple[float, float]:
    """``phi(r)`` and ``phi'(r)`` for ``0 <= r <= 1`` (the module docstring's three pieces;
    :func:`_phi_fraction`, its slope divided out)."""
    phi, num, den = _phi_fraction(r, 1.0 / k.one_b, k)
    return phi, num / den


@njit(cache=True)
def _path(p_up: float, p_dn: float, kc: float, k: FlowConsts) -> tuple[float, float, float]:
    """Signed flow (kg/s) through a path of conductance times density ``kc`` from ``p_up``
    to ``p_dn``, and its derivatives by ``p_up`` and ``p_dn`` (as :func:`iso6358_flow_partials`)."""
    forward = p_up >= p_dn
    p_hi = p_up if forward else p_dn
    p_lo = p_dn if forward else p_up
    r = max(p_lo, 0.0) / p_hi if p_hi > 0.0 else 1.0  # no flow when both are <= 0
    phi, dphi = _phi(r, k)
    f = kc * p_hi * phi
    d_hi = kc * (phi - r * dphi)
    d_lo = kc * dphi
    if forward:
        return f, d_hi, d_lo
    return -f, -d_lo, -d_hi


def iso6358_flow_partials(
    p_up: Any, p_dn: Any, C: Any, b: Any, rho_0: Any, r_lin: Any = 1e-3
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """ISO 6358 mass flow and its partial derivatives.

    Returns:
        ``(mdot, dmdot/dp_up, dmdot/dp_dn)``; ``mdot`` as in :func:`iso6358_flow` (kg/s),
        the derivatives in kg/(s Pa). At the kink ``r = r0`` the derivative of the linear
        piece is returned. Element by element through the compiled flow of the chamber
        model (:func:`_path`), so the formula exists once.
    """
    arrs = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (p_up, p_dn, C, b, rho_0, r_lin)))
    flat = [np.ascontiguousarray(a).ravel() for a in arrs]
    out = np.empty((3, flat[0].size))
    _paths(*flat, out)
    return tuple(o.reshape(arrs[0].shape) for o in out)


@njit(cache=True)
def _paths(p_up, p_dn, C, b, rho_0, r_lin, out):
    for j in range(p_up.size):
        r0 = 1.0 - r_lin[j]
        x0 = min(max((r0 - b[j]) / (1.0 - b[j]), 0.0), 1.0)
        k = FlowConsts(0.0, 0.0, C[j], rho_0[j], b[j], 1.0 - b[j], r0, -math.sqrt(max(1.0 - x0 * x0, 0.0)) / (1.0 - r0),
                       0.0)
        out[0, j], out[1, j], out[2, j] = _path(p_up[j], p_dn[j], C[j] * rho_0[j], k)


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


@njit(cache=True, inline="always")
def _path_factors(s: float, k: FlowConsts) -> tuple[float, float]:
    """Conductance times density of the atmosphere and the vacuum path at valve position
    ``s`` (clipped to [0, 1])."""
    s = min(max(s, 0.0), 1.0)
    return ((1.0 - s) * k.C) * k.rho_0, (s * k.C) * k.rho_0


@njit(cache=True, inline="always")
def _phi_fraction(r: float, inv_one_b: float, k: FlowConsts) -> tuple[float, float, float]:
    """:func:`_phi` with its slope as a fraction: ``phi(r)``, and ``num, den`` with
    ``phi'(r) = num / den`` (``den > 0``), so that the Newton step of the chamber solve
    divides once (see :func:`_rate_inside`). ``inv_one_b`` is ``1 / (1 - b)``."""
    if r > k.r0:
        return k.lin_slope * (r - 1.0), k.lin_slope, 1.0
    x = min(max((r - k.b) * inv_one_b, 0.0), 1.0)
    root = math.sqrt(max(1.0 - x * x, 1e-300))
    return root, -x * inv_one_b, root


@njit(cache=True, inline="always")
def _rate_inside(p: float, ka: float, kv: float, p_vac: float, k: FlowConsts) -> tuple[float, float, float]:
    """:func:`_rate_and_slope` for ``p_vac <= p <= p_atm`` (both paths forward), with the
    path factors ``ka, kv`` of :func:`_path_factors` and the vacuum level ``p_vac``: the
    rate ``g`` and its slope as a fraction ``q / d`` (``d > 0``). Scalars in, scalars out and
    no branch but :func:`_phi_fraction`'s pieces: the batched solve
    (:func:`chamber_solve_lanes`) runs it over many actuators at once, in SIMD lanes.

    Why a fraction: the slope ``g' = gain (ka phi_a' - kv (phi_v - r_v phi_v'))`` has each
    path's ``phi'`` divide by its square root; the Newton step then divides by
    ``1 - dt g'``. Brought over the common denominator ``d`` of the two roots, the step
    divides once (:func:`_newton_update`), and ``p / p_atm``, ``(r - b) / (1 - b)`` are
    products by reciprocals that the compiler hoists out of the solve's loop: a division
    costs several multiplications' time in SIMD code, and the solve is the step's largest part."""
    inv_one_b = 1.0 / k.one_b
    phi_a, n_a, d_a = _phi_fraction(p * (1.0 / k.p_atm), inv_one_b, k)
    r_v = p_vac / p
    phi_v, n_v, d_v = _phi_fraction(r_v, inv_one_b, k)
    m_in = ka * k.p_atm * phi_a
    m_out = kv * p * phi_v
    q = k.gain * (ka * n_a * d_v - kv * (phi_v * d_a * d_v - r_v * n_v * d_a))
    return k.gain * (m_in - m_out), q, d_a * d_v


@njit(cache=True)
def _rate_fraction(p: float, s: float, k: FlowConsts) -> tuple[float, float, float]:
    """Chamber pressure rate ``g(p)`` (Pa/s) at valve position ``s`` and its slope
    ``g'(p) = q / d`` (1/s; ``d > 0``), as ``(g, q, d)``.

    Inside ``[p_vac, p_atm]`` both paths flow forward (atmosphere -> chamber -> vacuum) and
    the known directions are built in (:func:`_rate_inside`); outside it (only if a caller
    starts the chamber there) the general signed flows of :func:`_path` apply."""
    ka, kv = _path_factors(s, k)
    if k.p_vac <= p <= k.p_atm:
        return _rate_inside(p, ka, kv, k.p_vac, k)
    m_in, _, dm_in = _path(k.p_atm, p, ka, k)
    m_out, dm_out, _ = _path(p, k.p_vac, kv, k)
    return k.gain * (m_in - m_out), k.gain * (dm_in - dm_out), 1.0


@njit(cache=True)
def _rate_and_slope(p: float, s: float, k: FlowConsts) -> tuple[float, float]:
    """Chamber pressure rate ``g(p)`` (Pa/s) and ``g'(p)`` (1/s) at valve position ``s``
    (:func:`_rate_fraction`, its slope divided out)."""
    g, q, d = _rate_fraction(p, s, k)
    return g, q / d


@njit(cache=True)
def _rates(p: np.ndarray, s: np.ndarray, k: FlowConsts, g: np.ndarray, dg: np.ndarray) -> None:
    for j in range(p.size):
        g[j], dg[j] = _rate_and_slope(p[j], s[j], k)


def _rate_arrays(p_a: Any, s: Any, params: ActuatorParams) -> tuple[np.ndarray, np.ndarray]:
    p, s = np.broadcast_arrays(np.asarray(p_a, dtype=float), np.asarray(s, dtype=float))
    g, dg = np.empty(p.shape), np.empty(p.shape)
    _rates(np.ascontiguousarray(p).ravel(), np.ascontiguousarray(s).ravel(), flow_consts(params), g.ravel(), dg.ravel())
    return g, dg


def chamber_pressure_rate(p_a: Any, s: Any, params: ActuatorParams) -> np.ndarray:
    """Chamber pressure rate ``dp_a/dt`` (Pa/s) at pressure ``p_a`` (Pa) and valve position ``s``.

    ``(n R T / V_a) (mdot_atm->chamber - mdot_chamber->vac)`` with CONSTANT chamber volume:
    the chamber's air-spring stiffness about the operating point is lumped into the mount's
    ``k_2``, so the actuator only supplies ``F_air`` (see the module docstring). Non-increasing
    in ``p_a``; ``>= 0`` at ``p_vac`` and ``<= 0`` at ``p_atm``. Broadcasts.
    """
    return _rate_arrays(p_a, s, params)[0]


def chamber_pressure_rate_slope(p_a: Any, s: Any, params: ActuatorParams) -> np.ndarray:
    """``d(dp_a/dt)/dp_a`` (1/s), analytic; always ``<= 0``. Useful for linearisation."""
    return _rate_arrays(p_a, s, params)[1]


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


@njit(cache=True)
def _chamber_solve(p0: float, s: float, dt: float, k: FlowConsts, atol: float, max_iter: int) -> float:
    """Backward Euler for the chamber: the root of ``h(p) = p - p0 - dt g(p)`` (see
    :func:`chamber_step`), by Newton steps safeguarded by bisection of the bracket
    ``[min(p_vac, p0), max(p_atm, p0)]``, which shrinks with every evaluation."""
    lo0, hi0 = min(k.p_vac, p0), max(k.p_atm, p0)
    lo, hi = lo0, hi0
    p = p0
    for _ in range(max_iter):
        g, q, d = _rate_fraction(p, s, k)
        p, lo, hi, done = _newton_update(p, p0, lo, hi, g, q, d, dt, atol)
        if done:
            break
    return min(max(p, lo0), hi0)


@njit(cache=True, inline="always")
def _newton_update(p: float, p0: float, lo: float, hi: float, g: float, q: float, d: float, dt: float,
                   atol: float) -> tuple[float, float, float, bool]:
    """One iteration of :func:`_chamber_solve` after its evaluation of the rate ``g`` and
    slope ``q / d`` at ``p`` (:func:`_rate_fraction`): the next iterate, the bracket, and
    whether it has converged (the iterate then is the result). One code for the scalar
    solve and the batched one (:func:`chamber_solve_lanes`). The Newton step
    ``h / (1 - dt g')`` is taken as ``h d / (d - dt q)``: one division."""
    h = p - p0 - dt * g
    if abs(h) < atol:
        return p, lo, hi, True
    if h > 0.0:
        hi = p
    elif h < 0.0:
        lo = p
    p_newton = p - h * d / (d - dt * q)
    if lo < p_newton < hi:
        # Converged when the step is below atol: |h| <= |step| (h' >= 1), and Newton leaves
        # a residual of order step^2, far below atol; no need to evaluate the rate once more.
        return p_newton, lo, hi, abs(p_newton - p) < atol
    return 0.5 * (lo + hi), lo, hi, False


#: Rows of the scratch of :func:`chamber_solve_lanes` (an array (rows, lanes)): the
#: inputs (start pressure, valve position, time step, vacuum level, whether to solve), then
#: the iterate (the result) and its bracket.
LANE_P0, LANE_S, LANE_DT, LANE_PVAC, LANE_TODO, LANE_P, LANE_LO, LANE_HI = range(8)
LANE_ROWS = 8


@njit(cache=True, inline="always")
def chamber_solve_lanes(w: np.ndarray, row: int, n: int, k: FlowConsts, atol: float, max_iter: int) -> None:
    """:func:`_chamber_solve` for ``n`` actuators at once, bit for bit, in the columns of
    ``w[row + LANE_*]`` (see :data:`LANE_P0`): lanes whose ``LANE_TODO`` row is not 0 are
    solved, the result in ``LANE_P`` (the other lanes' is meaningless).

    Why: the scalar solve's early exits and bisection branches serialise it, and its chain
    of divisions and square roots waits on each other's latency (about 120 ns a solve).
    Here every pending lane takes the same iteration, :func:`_newton_update` (the scalar
    solve's own), a lane that has converged keeps its value (a select, not a branch), and
    the iterations go on while any lane is pending: the lanes' loop compiles to SIMD code
    (the compiler may not reorder floating-point operations, so a lane gets exactly the
    scalar solve's result). A lane the fast path cannot take (a start outside
    ``[p_vac, p_atm]``, which keeps every iterate inside and both flows forward, see
    :func:`_rate_inside`) is solved by the scalar solve itself.

    Call it from a function compiled with ``error_model="numpy"``: the lanes not solved
    hold any numbers, and a division by zero there must give inf, not raise."""
    p0s, ss, dts, pvs = w[row + LANE_P0], w[row + LANE_S], w[row + LANE_DT], w[row + LANE_PVAC]
    todo, ps, los, his = w[row + LANE_TODO], w[row + LANE_P], w[row + LANE_LO], w[row + LANE_HI]
    fallback = False
    for e in range(n):
        p0 = p0s[e]
        inside = pvs[e] <= p0 and p0 <= k.p_atm
        fallback = fallback or (todo[e] != 0.0 and not inside)
        todo[e] = 1.0 if (todo[e] != 0.0 and inside) else (2.0 if todo[e] != 0.0 else 0.0)
        ps[e] = p0
        los[e] = min(pvs[e], p0)
        his[e] = max(k.p_atm, p0)
    for _ in range(max_iter):
        pending = 0
        for e in range(n):  # the SIMD loop: no branch, every lane computed
            go = todo[e] == 1.0
            p = ps[e]
            ka, kv = _path_factors(ss[e], k)
            g, q, d = _rate_inside(p, ka, kv, pvs[e], k)
            p_n, lo_n, hi_n, done = _newton_update(p, p0s[e], los[e], his[e], g, q, d, dts[e], atol)
            ps[e] = p_n if go else p
            los[e] = lo_n if go else los[e]
            his[e] = hi_n if go else his[e]
            todo[e] = 0.0 if (go and done) else todo[e]
            pending += 1 if (go and not done) else 0
        if pending == 0:
            break
    for e in range(n):
        p0 = p0s[e]
        ps[e] = min(max(ps[e], min(pvs[e], p0)), max(k.p_atm, p0))
    if fallback:
        for e in range(n):
            if todo[e] == 2.0:
                ke = FlowConsts(k.p_atm, pvs[e], k.C, k.rho_0, k.b, k.one_b, k.r0, k.lin_slope, k.gain)
                ps[e] = _chamber_solve(p0s[e], ss[e], dts[e], ke, atol, max_iter)


@njit(cache=True)
def _chamber_solve_all(p0, s, dt, k, atol, max_iter, out):
    for j in range(p0.size):
        out[j] = _chamber_solve(p0[j], s[j], dt, k, atol, max_iter)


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
    pressure bound holds for ANY step size. The root is found by a safeguarded Newton
    iteration: analytic Newton steps, a bisection of the bracket (initially
    ``[p_vac, p_atm]``, shrunk with every evaluation) whenever a Newton step leaves it, until
    ``|h| < tol p_atm`` or a Newton step below ``tol p_atm`` (its residual is of the order
    of the step squared), or ``max_iter`` iterations. One compiled iteration serves every
    caller (this function, :class:`PneumaticActuator`, the plant and the environments), so
    they agree bit for bit; arrays are solved element by element.

    If ``p_a`` itself lies outside ``[p_vac, p_atm]`` (only possible when a caller starts it
    there), the bracket is widened to include it and the result is kept in that bracket; it
    then moves monotonically toward the physical range.

    Returns:
        the new pressure (Pa), broadcast shape of ``p_a`` and ``s_next``.
    """
    dt = _check_dt(dt)
    p0 = _check_finite("p_a", p_a)
    s = _check_finite("s_next", s_next)
    k = flow_consts(params)
    atol = tol * params.p_atm
    if p0.ndim == 0 and s.ndim == 0:
        return np.float64(_chamber_solve(float(p0), float(s), dt, k, atol, max_iter))
    p0, s = np.broadcast_arrays(p0, s)
    out = np.empty(p0.shape)
    _chamber_solve_all(np.ascontiguousarray(p0).ravel(), np.ascontiguousarray(s).ravel(), dt, k, atol, max_iter,
                       out.ravel())
    return out


class ActuatorConsts(NamedTuple):
    """What the compiled actuator step needs: the :class:`FlowConsts` fields (the compiled
    flow functions read either bundle) and the constants of the time step. Flat, no nested
    bundle, so that numba's parallel loops accept it. Build with :meth:`of`.
    """

    p_atm: float
    p_vac: float
    C: float
    rho_0: float
    b: float
    one_b: float
    r0: float
    lin_slope: float
    gain: float
    A_a: float  # m^2, area the chamber pressure acts through on slug 2
    dt: float  # s, simulation step
    lag: float  # 1 - exp(-dt / tau_v): the valve's exact first-order lag over one step
    atol: float  # Pa, Newton tolerance of the chamber solve
    max_iter: int  # Newton iterations at most
    delay_steps: int  # valve dead time in whole steps

    @classmethod
    def of(cls, params: ActuatorParams, dt: float) -> ActuatorConsts:
        dt = _check_dt(dt)
        return cls(
            *flow_consts(params), float(params.A_a), dt, -math.expm1(-dt / params.tau_v), 1e-9 * params.p_atm, 50,
            int(round(params.dead_time / dt)),
        )


class ActuatorState(NamedTuple):
    """State of N actuators, updated in place by :func:`actuator_step`.

    ``p_a`` (N,) chamber pressure [Pa]; ``valve`` (N,) valve position in [0, 1];
    ``pending`` (N, D) commands on their way through the dead time of D steps (a ring buffer,
    D >= 1 so that the array exists; only ``delay_steps`` entries are used); ``head`` (N,)
    the ring buffer's read position. Then the unit's own constants (:func:`set_unit`; the
    nominal ones by default): ``p_vac`` (N,) the vacuum level [Pa], ``speed`` (N,) the chamber
    rate's factor ``C V_a0 / (C_0 V_a)``, ``lag`` (N,) the valve's lag per step. (:class:`
    mount_env.plant.PlantState` carries the same fields beside the mount's: :func:`actuator_step`
    takes either.)
    """

    p_a: np.ndarray
    valve: np.ndarray
    pending: np.ndarray
    head: np.ndarray
    p_vac: np.ndarray
    speed: np.ndarray
    lag: np.ndarray

    @classmethod
    def zeros(cls, n: int, consts: ActuatorConsts) -> ActuatorState:
        """N actuators at rest: valve to atmosphere, chamber at ``p_atm``, no command pending;
        every unit the nominal one of ``consts``."""
        return cls(
            np.full(n, consts.p_atm), np.zeros(n), np.zeros((n, max(consts.delay_steps, 1))),
            np.zeros(n, dtype=np.int64), np.full(n, consts.p_vac), np.ones(n), np.full(n, consts.lag),
        )


def set_unit(st: Any, i: int, ac: ActuatorConsts, params: ActuatorParams, nominal: ActuatorParams) -> None:
    """Make actuator ``i`` of ``st`` the unit ``params``, a variant of ``nominal`` (the one
    ``ac`` was built of) in the vacuum level ``p_vac``, the chamber volume ``V_a``, the
    conductance ``C`` and the valve lag ``tau_v``; any other difference is refused (it would
    need constants of its own). The chamber rate scales as ``C / V_a``, which backward Euler
    takes as a step ``dt C V_a0 / (C_0 V_a)`` (bit for bit the nominal step when equal)."""
    if params is nominal:
        st.p_vac[i], st.speed[i], st.lag[i] = ac.p_vac, 1.0, ac.lag
        return
    check_unit(params, nominal)
    st.p_vac[i] = params.p_vac
    st.speed[i] = 1.0 if (params.C == nominal.C and params.V_a == nominal.V_a) else (
        (params.C / nominal.C) * (nominal.V_a / params.V_a))
    st.lag[i] = ac.lag if params.tau_v == nominal.tau_v else -math.expm1(-ac.dt / params.tau_v)


def check_unit(params: ActuatorParams, nominal: ActuatorParams) -> None:
    """Refuse a unit that differs from ``nominal`` in more than :data:`UNIT_FIELDS`."""
    diff = [f.name for f in dataclasses.fields(ActuatorParams)
            if f.name not in UNIT_FIELDS and getattr(params, f.name) != getattr(nominal, f.name)]
    if diff:
        raise ConfigError(f"actuator unit: {', '.join(diff)} differ(s) from the env's actuator; only "
                          f"{', '.join(UNIT_FIELDS)} may vary per episode")


#: the actuator parameters that may differ between the units of one batch (:func:`set_unit`)
UNIT_FIELDS = ("p_vac", "V_a", "C", "tau_v")


def reset_actuator(st: Any, i: int, p_atm: float) -> None:
    """Actuator ``i`` of state ``st`` (an :class:`ActuatorState` or a plant state) at rest."""
    st.p_a[i] = p_atm
    st.valve[i] = 0.0
    st.pending[i] = 0.0
    st.head[i] = 0


@njit(cache=True, inline="always")
def valve_move(s: float, u: float, lag: float) -> float:
    """Valve position after one step from ``s`` with the command ``u`` (clipped to [0, 1])
    held: its exact first-order lag, ``lag = 1 - exp(-dt / tau_v)``."""
    u = min(max(u, 0.0), 1.0)
    return s + (u - s) * lag


@njit(cache=True, inline="always")
def actuator_step(i: int, u: float, ac: ActuatorConsts, st: ActuatorState) -> float:
    """Advance actuator ``i`` by one step ``ac.dt`` with command ``u`` (clipped to [0, 1]).

    The command first passes the dead time (it reaches the valve ``delay_steps`` steps
    later), then the valve moves by its exact lag and the chamber by backward Euler with the
    new valve position. Returns the new chamber pressure [Pa] (also in ``st.p_a[i]``)."""
    if ac.delay_steps > 0:
        h = st.head[i]
        u_now = st.pending[i, h]
        st.pending[i, h] = u
        st.head[i] = (h + 1) % ac.delay_steps
        u = u_now
    s = valve_move(st.valve[i], u, st.lag[i])
    k = FlowConsts(ac.p_atm, st.p_vac[i], ac.C, ac.rho_0, ac.b, ac.one_b, ac.r0, ac.lin_slope, ac.gain)
    p = _chamber_solve(st.p_a[i], s, ac.dt * st.speed[i], k, ac.atol, ac.max_iter)
    st.valve[i] = s
    st.p_a[i] = p
    return p


@njit(cache=True)
def _actuator_run(u_seq: np.ndarray, ac: ActuatorConsts, st: ActuatorState, p_out: np.ndarray, s_out: np.ndarray):
    """Every actuator of ``st`` through the commands ``u_seq`` (T, N); states after each step."""
    for t in range(u_seq.shape[0]):
        for i in range(u_seq.shape[1]):
            p_out[t, i] = actuator_step(i, u_seq[t, i], ac, st)
            s_out[t, i] = st.valve[i]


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
    ``i + k``. Stepping is the compiled :func:`actuator_step`, the one the plant and the
    environments use.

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
        self.consts = ActuatorConsts.of(params, self.dt)
        self.delay_steps = self.consts.delay_steps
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
        self.state = ActuatorState.zeros(1 if self.n is None else self.n, self.consts)
        self.state.p_a[:] = p_arr.ravel()
        self.state.valve[:] = s_arr.ravel()

    def _as_state(self, name: str, value: Any) -> np.ndarray:
        arr = _check_finite(name, value)
        try:
            return np.array(np.broadcast_to(arr, self._shape), dtype=float)
        except ValueError:
            raise ValueError(
                f"{name}: got shape {arr.shape}, expected a scalar"
                + ("" if self.n is None else f" or shape ({self.n},)")
            ) from None

    def _out(self, arr: np.ndarray) -> float | np.ndarray:
        return float(arr[0]) if self.n is None else arr.copy()

    @property
    def p_a(self) -> float | np.ndarray:
        """Chamber pressure (Pa, absolute)."""
        return self._out(self.state.p_a)

    @property
    def s(self) -> float | np.ndarray:
        """Valve position in [0, 1] (1 = fully open to vacuum)."""
        return self._out(self.state.valve)

    @property
    def force(self) -> float | np.ndarray:
        """Air force on slug 2, ``A_a (p_atm - p_a)`` (N)."""
        return self._out(air_force(self.state.p_a, self.params))

    # -- stepping
    def step(self, u: Any) -> float | np.ndarray:
        """Advance one ``dt`` with command ``u`` (clipped to [0, 1]); return the new ``p_a``.

        The (delayed) command is held over the step: the valve moves by its exact lag, then
        the chamber by backward Euler with the new valve position.

        Raises:
            ValueError: ``u`` not finite or of the wrong shape.
        """
        self.simulate(self._as_state("u", u)[None])
        return self._out(self.state.p_a)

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
        n = 1 if self.n is None else self.n
        u2 = np.ascontiguousarray(np.broadcast_to(u_seq.reshape(T, -1), (T, n)), dtype=float)
        p_out, s_out = np.empty((T, n)), np.empty((T, n))
        _actuator_run(u2, self.consts, self.state, p_out, s_out)
        shape = (T,) + self._shape
        return p_out.reshape(shape), s_out.reshape(shape)

    def __repr__(self) -> str:
        batch = "" if self.n is None else f", n={self.n}"
        return f"PneumaticActuator(dt={self.dt!r}{batch}, delay_steps={self.delay_steps})"
