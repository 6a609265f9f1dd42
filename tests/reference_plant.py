"""The plant written a second time, plainly, in NumPy and Python floats: the reference the
compiled step (:func:`mount_env.plant.plant_step`) is held to, and the baseline of
``benchmarks/bench_simulator.py``.

It shares nothing with the compiled path but the discretisation matrices: the ISO 6358 flow,
the chamber's backward-Euler Newton solve, the valve lag and dead time and the mount step are
each written out here from the formulas in docs/actuator.md and docs/model.md. It is slow on
purpose (one NumPy step per sample, as the package's plant was before the compiled step).
"""

from __future__ import annotations

import math

import numpy as np

from mount_env.model import LinearMount
from mount_env.params import ActuatorParams, MountParams, NonlinearParams
from mount_env.plant import Discretisation


def _phi(r: float, b: float, r_lin: float) -> tuple[float, float]:
    """ISO 6358 ``phi(r)`` with its laminar end, and its slope."""
    r0 = 1.0 - r_lin
    if r > r0:
        x0 = min(max((r0 - b) / (1.0 - b), 0.0), 1.0)
        slope = -math.sqrt(max(1.0 - x0 * x0, 0.0)) / (1.0 - r0)
        return slope * (r - 1.0), slope
    x = min(max((r - b) / (1.0 - b), 0.0), 1.0)
    root = math.sqrt(max(1.0 - x * x, 1e-300))
    return root, -x / ((1.0 - b) * root)


def chamber_rate(p: float, s: float, a: ActuatorParams) -> tuple[float, float]:
    """``dp_a/dt`` and its slope for ``p`` in ``[p_vac, p_atm]`` (both paths flow forward)."""
    s = min(max(s, 0.0), 1.0)
    k_atm, k_vac = (1.0 - s) * a.C * a.rho_0, s * a.C * a.rho_0
    phi_a, dphi_a = _phi(p / a.p_atm, a.b, a.r_lin)
    r_v = a.p_vac / p
    phi_v, dphi_v = _phi(r_v, a.b, a.r_lin)
    gain = a.n * a.R * a.T / a.V_a
    rate = gain * (k_atm * a.p_atm * phi_a - k_vac * p * phi_v)
    slope = gain * (k_atm * dphi_a - k_vac * (phi_v - r_v * dphi_v))
    return rate, slope


def chamber_solve(p0: float, s: float, dt: float, a: ActuatorParams) -> float:
    """Backward Euler: the root of ``p - p0 - dt g(p)`` in ``[p_vac, p_atm]``, by Newton
    with bisection when a step leaves the bracket."""
    lo, hi, p = a.p_vac, a.p_atm, p0
    atol = 1e-9 * a.p_atm
    for _ in range(50):
        g, dg = chamber_rate(p, s, a)
        h = p - p0 - dt * g
        if abs(h) < atol:
            break
        hi, lo = (p, lo) if h > 0 else (hi, p) if h < 0 else (hi, lo)
        step = h / (1.0 - dt * dg)
        if lo < p - step < hi:
            p -= step
            if abs(step) < atol:
                break
        else:
            p = 0.5 * (lo + hi)
    return min(max(p, a.p_vac), a.p_atm)


def simulate_reference(
    mount: MountParams, dt: float, actuator: ActuatorParams, nonlinear: NonlinearParams,
    x: np.ndarray, u: np.ndarray,
) -> np.ndarray:
    """``F_T`` (T,) for the engine displacement ``x`` (T,) and valve command ``u`` (T,),
    ``u[k]`` held over ``k -> k+1``, from rest."""
    lm = LinearMount.from_params(mount)
    d = Discretisation.of(lm, dt)
    a = actuator
    lag = -math.expm1(-dt / a.tau_v)
    delay = int(round(a.dead_time / dt))
    pending = [0.0] * delay
    c_q = np.array([nonlinear.c_q1, nonlinear.c_q2]) if nonlinear.orifice_turbulence else np.zeros(2)
    k_r_beta = mount.k_r * nonlinear.beta if nonlinear.rubber_stiffening else 0.0

    def force(z, xk, f):
        return float(lm.C[0] @ z + lm.D[0] @ np.array([xk, f]) + k_r_beta * xk**3)

    z, p, s = np.zeros(4), a.p_atm, 0.0
    F = np.empty(x.size)
    F[0] = force(z, x[0], 0.0)
    for k in range(x.size - 1):
        cmd = u[k]
        if delay:
            pending.append(cmd)
            cmd = pending.pop(0)
        s = s + (min(max(cmd, 0.0), 1.0) - s) * lag
        p_new = chamber_solve(p, s, dt, a)
        f0, f1 = a.A_a * (a.p_atm - p), a.A_a * (a.p_atm - p_new)
        w = -c_q * np.abs(z[1::2]) * z[1::2]
        z = d.Phi @ z + d.G0 @ np.array([x[k], f0]) + d.G1 @ np.array([x[k + 1], f1]) + d.Gw @ w
        p = p_new
        F[k + 1] = force(z, x[k + 1], f1)
    return F
