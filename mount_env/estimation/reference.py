"""Reference implementations of the filters in :mod:`.ekf`, kept to prove them right.

Nothing in the package's production paths runs these; ``tests/test_ekf.py`` holds each equal
to its production counterpart, link by link:

- :class:`FilterpyJointEKF`: the joint filter on filterpy's ``ExtendedKalmanFilter`` (filterpy
  does the covariance algebra), against which the compiled :class:`~.ekf.JointEKF` is
  tested. Also what ``identify_joint(..., filter_impl="filterpy")`` and the speed benchmark
  (``benchmarks/bench_identify.py``) run.
- :func:`observer_step`: the joint filter with its parameters known and held, reduced to
  its slug block (equal to :class:`~.ekf.JointEKF` with a zero parameter covariance).
- :func:`linear_observer_step`: the same with the RK4 step as the precomputed linear map of
  :func:`~.ekf.observer_matrices`; its covariance recursion is the one
  :func:`~.ekf.observer_gains` tabulates, so :func:`~.ekf.gain_observer_step` with those gains
  is the same filter.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .ekf import (
    N_STATE,
    EKFHistory,
    JointConsts,
    JointModel,
    _measurement,
    _observer_riccati,
    _rk4,
    _symmetrize,
    measurement,
    rk4_step,
)

__all__ = ["FilterpyJointEKF", "observer_step", "linear_observer_step"]


class FilterpyJointEKF:
    """The joint filter of :class:`~.ekf.JointEKF` on filterpy's ``ExtendedKalmanFilter``.

    Same arguments and methods as :class:`~.ekf.JointEKF`. The nonlinear prediction
    overrides filterpy's ``predict_x`` and sets ``F`` there; filterpy does the covariance
    algebra (predict ``F P F^T + Q``, Joseph update), then ``P`` is symmetrised as the
    compiled filter keeps it.
    """

    def __init__(self, model: JointModel, dt: float, xi0: np.ndarray, P0: np.ndarray, Q: np.ndarray, R: float):
        from filterpy.kalman import ExtendedKalmanFilter

        consts = model.consts
        step_dt = float(dt)

        class _EKF(ExtendedKalmanFilter):
            def predict_x(self, u=0):
                x0, x1, f0, f1 = u
                xi_next, F = rk4_step(self.x[:, 0], x0, x1, step_dt, consts, f0, f1)
                self.F = F
                self.x = xi_next.reshape(-1, 1)

        self.model = model
        self.dt = step_dt
        self._f = _EKF(dim_x=N_STATE, dim_z=1)
        self._f.x = np.array(xi0, dtype=float).reshape(-1, 1)
        self._f.P = np.array(P0, dtype=float).copy()
        self._f.Q = np.array(Q, dtype=float).copy()
        self._f.R = np.array([[float(R)]])

    @property
    def xi(self) -> np.ndarray:
        """(9,) the state estimate (a copy)."""
        return self._f.x[:, 0].copy()

    @property
    def P(self) -> np.ndarray:
        """(9, 9) the covariance (a copy)."""
        return self._f.P.copy()

    def set_covariance(self, P: np.ndarray) -> None:
        """Replace the covariance (9, 9)."""
        self._f.P = np.array(P, dtype=float)

    def step(
        self, x_prev: float, x_now: float, y_now: float, f_prev: float = 0.0, f_now: float = 0.0
    ) -> float:
        """As :meth:`~.ekf.JointEKF.step`: returns the innovation [N]."""
        consts = self.model.consts
        self._f.predict(u=(float(x_prev), float(x_now), float(f_prev), float(f_now)))
        # Column shapes throughout, as filterpy expects ((1, 1) measurement and prediction).
        self._f.update(
            np.array([[float(y_now)]]),
            HJacobian=lambda s: measurement(s[:, 0], x_now, consts)[1].reshape(1, -1),
            Hx=lambda s: np.array([[measurement(s[:, 0], x_now, consts)[0]]]),
        )
        self._f.P = 0.5 * (self._f.P + self._f.P.T)
        return float(self._f.y[0, 0])

    def run(self, x: np.ndarray, y: np.ndarray) -> EKFHistory:
        """As :meth:`~.ekf.JointEKF.run` (input ``x`` [m], measurement ``y`` [N], both (T,))."""
        T = len(x)
        hist = EKFHistory(np.zeros((T, N_STATE)), np.zeros((T, N_STATE)), np.zeros(T), np.zeros(T), T)
        hist.xi[0] = self.xi
        hist.sd[0] = np.sqrt(np.maximum(np.diag(self._f.P), 0.0))
        for k in range(1, T):
            hist.innovation[k] = self.step(x[k - 1], x[k], y[k])
            hist.S[k] = float(self._f.S[0, 0])
            hist.xi[k] = self._f.x[:, 0]
            d = np.diag(self._f.P)
            hist.sd[k] = np.sqrt(np.maximum(d, 0.0))
            # The same fault test as the compiled loop.
            ok = np.isfinite(hist.innovation[k]) and hist.S[k] > 0.0
            ok = ok and bool(np.all(np.isfinite(hist.xi[k])) and np.all(np.isfinite(d)) and np.all(d >= 0.0))
            if not ok:
                hist.n_ok = k + 1
                break
        return hist


@njit(cache=True)
def observer_step(
    xi: np.ndarray, P4: np.ndarray, x0: float, x1: float, f0: float, f1: float, y: float, dt: float,
    c: JointConsts, Q4: np.ndarray, R: float,
) -> tuple[float, float]:
    """The joint EKF with its parameters known and held: the slug block alone, in place.

    ``xi`` (9,) keeps the log-parameters (unchanged here), ``P4`` (4, 4) is the slug
    covariance, ``Q4`` (4, 4) its process noise, ``c`` the :class:`~.ekf.JointConsts`. With a
    zero parameter covariance the joint filter never moves the parameters and its slug block
    evolves exactly like this. Returns (innovation [N], S [N^2]).
    """
    xp = np.empty(9)
    M = np.empty((4, 9))
    _rk4(xi, x0, x1, f0, f1, dt, c, xp, M, np.empty((4, 9)), np.empty((4, 9)), np.empty((5, 5)))
    Pp = np.empty((4, 4))
    for i in range(4):
        for j in range(4):
            v = 0.0
            for a in range(4):
                for b in range(4):
                    v += M[i, a] * P4[a, b] * M[j, b]
            Pp[i, j] = v + Q4[i, j]
    H = np.empty(9)
    h = _measurement(xp, x1, c, H)
    PHt = np.empty(4)
    for i in range(4):
        PHt[i] = Pp[i, 0] * H[0] + Pp[i, 2] * H[2]
    S = PHt[0] * H[0] + PHt[2] * H[2] + R
    innov = y - h
    K = PHt / S
    for i in range(4):
        xi[i] = xp[i] + K[i] * innov
    HP = np.empty(4)
    for j in range(4):
        HP[j] = H[0] * Pp[0, j] + H[2] * Pp[2, j]
    AP = np.empty((4, 4))
    for i in range(4):
        for j in range(4):
            AP[i, j] = Pp[i, j] - K[i] * HP[j]
    for i in range(4):
        APH = AP[i, 0] * H[0] + AP[i, 2] * H[2]
        for j in range(4):
            P4[i, j] = AP[i, j] - APH * K[j] + R * K[i] * K[j]
    _symmetrize(P4)
    return innov, S


@njit(cache=True)
def linear_observer_step(
    z: np.ndarray, P4: np.ndarray, x0: float, x1: float, f0: float, f1: float, y: float,
    Fz: np.ndarray, G: np.ndarray, HH: np.ndarray, Q4: np.ndarray, R: float, w: np.ndarray,
) -> tuple[float, float]:
    """:func:`observer_step` with the step as the precomputed linear map ``(Fz, G, HH)`` of
    :func:`~.ekf.observer_matrices` (same numbers to rounding), allocation-free: ``w`` is a
    (4, 13) workspace (``w[:, 10]`` receives the gain).

    ``z`` (4,) slug state and ``P4`` (4, 4) covariance are updated in place. Returns
    (innovation [N], S [N^2]).
    """
    zp = w[:, 0]
    for i in range(4):
        v = G[i, 0] * x0 + G[i, 1] * x1 + G[i, 2] * f0 + G[i, 3] * f1
        for j in range(4):
            v += Fz[i, j] * z[j]
        zp[i] = v
    S = _observer_riccati(P4, Fz, HH, Q4, R, w)
    h = HH[0] * x1
    for i in range(4):
        h += HH[1 + i] * zp[i]
    innov = y - h
    for i in range(4):
        z[i] = zp[i] + w[i, 10] * innov
    return innov, S
