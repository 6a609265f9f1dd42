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
    """``z[k+1] = Phi z[k] + g0 x[k] + g1 x[k+1]``, ``y[k] = h . z[k] + d x[k]``; fills y, Z."""
    T = x.size
    n = z0.size
    z = z0.copy()
    zn = np.empty(n)
    for k in range(T):
        acc = d * x[k]
        for i in range(n):
            acc += h[i] * z[i]
            Z[k, i] = z[i]
        y[k] = acc
        if k + 1 < T:
            for i in range(n):
                s = g0[i] * x[k] + g1[i] * x[k + 1]
                for j in range(n):
                    s += Phi[i, j] * z[j]
                zn[i] = s
            for i in range(n):
                z[i] = zn[i]


def simulate_output(mount, dt: float, x: np.ndarray, z0: np.ndarray | None = None):
    """Linear mount driven by ``x`` (T,) [m] from slug state ``z0`` (4,).

    Returns ``(F_T, Z)``: (T,) transmitted force [N] and (T, 4) slug states, exactly as
    :meth:`mount_env.plant.Plant.simulate` with no actuator (same discretisation).
    """
    lm = LinearMount.from_params(mount)
    disc = Discretisation.of(lm, dt)
    x = np.ascontiguousarray(x, dtype=float)
    z0 = np.zeros(4) if z0 is None else np.ascontiguousarray(z0, dtype=float)
    y = np.empty(x.size)
    Z = np.empty((x.size, 4))
    _lsim(disc.Phi, disc.G0[:, 0].copy(), disc.G1[:, 0].copy(), lm.C[0].copy(), float(lm.D[0, 0]), x, z0, y, Z)
    return y, Z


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
    mount = model.mount(theta)
    for j in range(N_Z0):
        e = np.zeros(N_Z0)
        e[j] = NUISANCE_SCALE[j]
        J[:, N_THETA + j], _ = simulate_output(mount, dt, zeros, e)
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

    def cost(pv, Rv):
        yy, _ = _output(model, dt, x, pv[:N_THETA], pv[N_THETA:])
        r = y - yy
        return float(r @ r) / Rv + float(lam_prior @ (pv - prior_mean) ** 2), r, yy

    c, r, yy = cost(p, R)
    lam = 1e-3
    converged = False
    it = 0
    for it in range(1, max_iter + 1):  # noqa: B007 (the count is reported after the loop)
        J = _jacobian(model, dt, x, p[:N_THETA], p[N_THETA:])
        H = J.T @ J / R + np.diag(lam_prior)
        g = J.T @ r / R - lam_prior * (p - prior_mean)
        accepted = False
        for _ in range(20):
            A = H + lam * np.diag(np.diag(H))
            step = np.linalg.solve(A, g)
            c_new, r_new, y_new = cost(p + step, R)
            if np.isfinite(c_new) and c_new <= c:
                p, c, r, yy = p + step, c_new, r_new, y_new
                lam = max(lam / 10.0, 1e-9)
                accepted = True
                break
            lam *= 10.0
        # Re-weight with the residual variance (the data tell the noise level).
        R_new = float(np.mean(r**2))
        if R_new > 0:
            R = R_new
            c, r, yy = cost(p, R)
        if not accepted or np.max(np.abs(step[:N_THETA])) < tol:
            converged = accepted
            break
    J = _jacobian(model, dt, x, p[:N_THETA], p[N_THETA:])
    F = J.T @ J / R
    H = F + np.diag(lam_prior)
    cov = np.linalg.inv(H)
    # Information on theta alone: Schur complement with the nuisance unknowns marginalised.
    Ftt, Ftz, Fzz = F[:N_THETA, :N_THETA], F[:N_THETA, N_THETA:], F[N_THETA:, N_THETA:]
    fisher_theta = Ftt - Ftz @ np.linalg.pinv(Fzz) @ Ftz.T
    _, Z = _output(model, dt, x, p[:N_THETA], p[N_THETA:])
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
