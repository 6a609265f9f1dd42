"""Output-error refinement: Gauss-Newton (Levenberg-Marquardt) on the whole record.

The joint EKF linearises each sample about the estimate it had then; on records whose
frequency content arrives in order (a sweep) it settles at a biased fixed point, because what
it learnt early was linearised about wrong parameters. Re-linearising every sample about the
current estimate and iterating is the iterated extended Kalman smoother; with no process
noise on the slug states it is Gauss-Newton on the output error::

    minimise  sum_k (F_T[k] - F_T,model[k](theta, z0))^2 / R  +  |theta - theta_prior|^2 / s0^2

over the log-parameters ``theta`` (as in :mod:`.ekf`), the initial slug state ``z0`` and a
constant force offset (removing the record means is exact only over whole periods; what is
left over is a constant the model must not explain with its parameters). The
prior term is the EKF's own initial covariance; it decides what happens along directions the
record does not determine (they stay at the initial guess, with sigma near ``s0``), and it is
negligible wherever the data speak. The model output is the exact (matrix-exponential,
first-order-hold) discretisation of :mod:`mount_env.plant`, run by a compiled loop.

The curvature ``H`` at the optimum is the Fisher information plus the prior: ``inv(H)`` is
the covariance reported with the identified parameters.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from ..model import LinearMount
from ..params import MountParams
from ..plant import Discretisation
from .ekf import JointModel

__all__ = ["simulate_output", "OutputErrorFit", "fit_output_error"]

N_THETA = 5
N_Z0 = 4
#: Nuisance unknowns after theta: z0 (4) and the force offset; their scales (m, m/s, m,
#: m/s, N) put them on the scale of theta.
NUISANCE_SCALE = np.array([1e-4, 1e-2, 1e-4, 1e-2, 1.0])
N_NUIS = NUISANCE_SCALE.size


@njit(cache=True)
def _lsim(Phi, g0, g1, h, d, x, z0, y, Z):
    """``z[k+1] = Phi z[k] + g0 x[k] + g1 x[k+1]``, ``y[k] = h . z[k] + d x[k]``; fills y, Z.

    Four states, held in scalars (``Phi`` (4, 4), ``g0, g1, h, z0`` (4,), ``x, y`` (T,),
    ``Z`` (T, 4)); the sums run in index order.
    """
    p00, p01, p02, p03 = Phi[0, 0], Phi[0, 1], Phi[0, 2], Phi[0, 3]
    p10, p11, p12, p13 = Phi[1, 0], Phi[1, 1], Phi[1, 2], Phi[1, 3]
    p20, p21, p22, p23 = Phi[2, 0], Phi[2, 1], Phi[2, 2], Phi[2, 3]
    p30, p31, p32, p33 = Phi[3, 0], Phi[3, 1], Phi[3, 2], Phi[3, 3]
    a0, a1, a2, a3 = g0[0], g0[1], g0[2], g0[3]
    b0, b1, b2, b3 = g1[0], g1[1], g1[2], g1[3]
    h0, h1, h2, h3 = h[0], h[1], h[2], h[3]
    s0, s1, s2, s3 = z0[0], z0[1], z0[2], z0[3]
    T = x.size
    for k in range(T):
        xk = x[k]
        y[k] = d * xk + h0 * s0 + h1 * s1 + h2 * s2 + h3 * s3
        Z[k, 0] = s0
        Z[k, 1] = s1
        Z[k, 2] = s2
        Z[k, 3] = s3
        if k + 1 < T:
            xn = x[k + 1]
            n0 = a0 * xk + b0 * xn + p00 * s0 + p01 * s1 + p02 * s2 + p03 * s3
            n1 = a1 * xk + b1 * xn + p10 * s0 + p11 * s1 + p12 * s2 + p13 * s3
            n2 = a2 * xk + b2 * xn + p20 * s0 + p21 * s1 + p22 * s2 + p23 * s3
            n3 = a3 * xk + b3 * xn + p30 * s0 + p31 * s1 + p32 * s2 + p33 * s3
            s0, s1, s2, s3 = n0, n1, n2, n3


@njit(cache=True)
def _normal_equations(J, r):
    """``J^T J`` (p, p) and ``J^T r`` (p,) in one pass over the T rows of ``J`` (T, p).

    Compiled and single-threaded on purpose: the sums are the same whatever the BLAS thread
    count, and no BLAS worker threads are woken (on a small shared machine, 2 cores, a
    threaded ``J.T @ r`` took 8 ms against 0.35 ms on one thread; this takes 2 ms).
    """
    T, n = J.shape
    G = np.zeros((n, n))
    g = np.zeros(n)
    for k in range(T):
        rk = r[k]
        for i in range(n):
            a = J[k, i]
            g[i] += a * rk
            for j in range(i, n):
                G[i, j] += a * J[k, j]
    for i in range(n):
        for j in range(i + 1, n):
            G[j, i] = G[i, j]
    return G, g


@njit(cache=True)
def _sum_squares(r):
    """``r . r`` (single-threaded, see :func:`_normal_equations`)."""
    v = 0.0
    for k in range(r.size):
        v += r[k] * r[k]
    return v


def _discretise(mount: MountParams, dt: float) -> tuple:
    """``(Phi, g0, g1, h, d)`` of :func:`_lsim` for a mount: the exact first-order-hold step
    of :class:`mount_env.plant.Discretisation` and the ``F_T`` output row."""
    lm = LinearMount.from_params(mount)
    disc = Discretisation.of(lm, dt)
    return disc.Phi, disc.G0[:, 0].copy(), disc.G1[:, 0].copy(), lm.C[0].copy(), float(lm.D[0, 0])


def _simulate(system, x: np.ndarray, z0: np.ndarray):
    y = np.empty(x.size)
    Z = np.empty((x.size, 4))
    _lsim(*system, x, z0, y, Z)
    return y, Z


def simulate_output(
    mount: MountParams, dt: float, x: np.ndarray, z0: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Linear mount driven by ``x`` (T,) [m] from slug state ``z0`` (4,).

    Returns ``(F_T, Z)``: (T,) transmitted force [N] and (T, 4) slug states, exactly as
    :meth:`mount_env.plant.Plant.simulate` with no actuator (same discretisation).
    """
    x = np.ascontiguousarray(x, dtype=float)
    z0 = np.zeros(4) if z0 is None else np.ascontiguousarray(z0, dtype=float)
    return _simulate(_discretise(mount, dt), x, z0)


@dataclass
class OutputErrorFit:
    """Result of :func:`fit_output_error`.

    Attributes:
        theta: (5,) log-parameters (see :data:`mount_env.estimation.ekf.PARAM_NAMES`).
        z0: (4,) initial slug state [m, m/s, m, m/s].
        offset: constant force offset [N] (model = simulation + offset).
        cov_theta: (5, 5) covariance of ``theta`` (inverse curvature, prior included).
        fisher_theta: (5, 5) information the data alone give on ``theta`` (``z0`` and the
            offset marginalised out), the basis of the identifiability figures.
        R: residual variance [N^2] the fit was weighted with (re-estimated from the fit).
        residual: (T,) measured minus model ``F_T`` [N].
        model_F_T: (T,) model ``F_T`` [N].
        Z: (T, 4) model slug states.
        iterations: Levenberg-Marquardt iterations taken.
        converged: whether the step fell below the tolerance.
    """

    theta: np.ndarray
    z0: np.ndarray
    offset: float
    cov_theta: np.ndarray
    fisher_theta: np.ndarray
    R: float
    residual: np.ndarray
    model_F_T: np.ndarray
    Z: np.ndarray
    iterations: int
    converged: bool


def _output(model: JointModel, dt, x, theta, nuis):
    """Model ``F_T`` and slug states for ``theta`` and the scaled nuisance unknowns."""
    q = nuis * NUISANCE_SCALE
    y, Z = simulate_output(model.mount(theta), dt, x, q[:N_Z0])
    return y + q[N_Z0], Z


def _jacobian(model: JointModel, dt, x, theta, nuis, h=1e-5):
    """d F_T / d [theta, nuisance]: central differences in theta, exact in the nuisance
    unknowns (the output is linear in them)."""
    T = x.size
    J = np.empty((T, N_THETA + N_NUIS))
    for j in range(N_THETA):
        e = np.zeros(N_THETA)
        e[j] = h
        yp, _ = _output(model, dt, x, theta + e, nuis)
        ym, _ = _output(model, dt, x, theta - e, nuis)
        J[:, j] = (yp - ym) / (2 * h)
    zeros = np.zeros(T)
    system = _discretise(model.mount(theta), dt)  # the free responses share one mount
    for j in range(N_Z0):
        e = np.zeros(N_Z0)
        e[j] = NUISANCE_SCALE[j]
        J[:, N_THETA + j], _ = _simulate(system, zeros, e)
    J[:, N_THETA + N_Z0] = NUISANCE_SCALE[N_Z0]
    return J


def fit_output_error(
    x: np.ndarray,
    y: np.ndarray,
    dt: float,
    model: JointModel,
    theta0: np.ndarray,
    R: float,
    prior_sigma: float,
    theta_prior: np.ndarray | None = None,
    max_iter: int = 60,
    tol: float = 1e-7,
) -> OutputErrorFit:
    """Levenberg-Marquardt MAP fit of ``theta``, ``z0`` and the offset to a record.

    Arguments:
        x: (T,) input displacement [m]; y: (T,) measured ``F_T`` [N] (dynamic parts).
        dt: sample interval [s].
        model: known constants and the scale of ``theta``.
        theta0: (5,) starting point.
        R: initial residual variance [N^2]; re-estimated from the residual as the fit goes.
        prior_sigma: prior standard deviation of each ``theta`` (log units).
        theta_prior: (5,) prior mean; default 0 (the initial guess).
        max_iter: iteration limit; tol: stop when the largest step in theta is below it.
    """
    x = np.ascontiguousarray(x, dtype=float)
    y = np.ascontiguousarray(y, dtype=float)
    theta_p = np.zeros(N_THETA) if theta_prior is None else np.asarray(theta_prior, float)
    lam_prior = np.concatenate([np.full(N_THETA, 1.0 / prior_sigma**2), np.zeros(N_NUIS)])
    p = np.concatenate([np.asarray(theta0, float), np.zeros(N_NUIS)])
    prior_mean = np.concatenate([theta_p, np.zeros(N_NUIS)])

    def cost(pv, Rv, r):
        return _sum_squares(r) / Rv + float(lam_prior @ (pv - prior_mean) ** 2)

    def output(pv):
        yy, Z = _output(model, dt, x, pv[:N_THETA], pv[N_THETA:])
        return y - yy, yy, Z

    r, yy, Z = output(p)
    c = cost(p, R, r)
    lam = 1e-3
    converged = False
    accepted = True  # "p moved since the last Jacobian"
    it = 0
    for it in range(1, max_iter + 1):  # noqa: B007 (the count is reported after the loop)
        J = _jacobian(model, dt, x, p[:N_THETA], p[N_THETA:])
        JtJ, Jtr = _normal_equations(J, r)
        H = JtJ / R + np.diag(lam_prior)
        g = Jtr / R - lam_prior * (p - prior_mean)
        accepted = False
        for _ in range(20):
            A = H + lam * np.diag(np.diag(H))
            step = np.linalg.solve(A, g)
            r_new, y_new, Z_new = output(p + step)
            c_new = cost(p + step, R, r_new)
            if np.isfinite(c_new) and c_new <= c:
                p, c, r, yy, Z = p + step, c_new, r_new, y_new, Z_new
                lam = max(lam / 10.0, 1e-9)
                accepted = True
                break
            lam *= 10.0
        # Re-weight with the residual variance (the data tell the noise level).
        R_new = float(np.mean(r**2))
        if R_new > 0:
            R = R_new
            c = cost(p, R, r)
        if not accepted or np.max(np.abs(step[:N_THETA])) < tol:
            converged = accepted
            break
    if accepted:  # else p is where the last Jacobian was taken
        J = _jacobian(model, dt, x, p[:N_THETA], p[N_THETA:])
    JtJ, _ = _normal_equations(J, r)
    F = JtJ / R
    H = F + np.diag(lam_prior)
    cov = np.linalg.inv(H)
    # Information on theta alone: Schur complement with the nuisance unknowns marginalised.
    Ftt, Ftz, Fzz = F[:N_THETA, :N_THETA], F[:N_THETA, N_THETA:], F[N_THETA:, N_THETA:]
    fisher_theta = Ftt - Ftz @ np.linalg.pinv(Fzz) @ Ftz.T
    return OutputErrorFit(
        theta=p[:N_THETA].copy(),
        z0=(p[N_THETA:] * NUISANCE_SCALE)[:N_Z0],
        offset=float(p[N_THETA + N_Z0] * NUISANCE_SCALE[N_Z0]),
        cov_theta=cov[:N_THETA, :N_THETA],
        fisher_theta=0.5 * (fisher_theta + fisher_theta.T),
        R=R,
        residual=r,
        model_F_T=yy,
        Z=Z,
        iterations=it,
        converged=converged,
    )
