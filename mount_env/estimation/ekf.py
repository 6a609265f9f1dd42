"""The joint extended Kalman filter: slug states and the five unknown parameters at once.

Only what a rig measures is used: the engine displacement ``x`` is the input, the transmitted
force ``F_T`` the measurement. Augmented state (9,)::

    xi = [x_1, x_1', x_2, x_2', th_c1, th_k1, th_c2, th_k2, th_kp],   p_j = p0_j exp(th_j)

The log-parameters keep every parameter positive and put them on one scale (values span
0.05 ... 2e4 in SI). Continuous dynamics are paper Eqs. (1)-(5) with ``P`` eliminated (see
:mod:`mount_env.model`); the parameters are constant (random walk with ``Q = 0`` unless
configured). Prediction is one classical RK4 step with ``x`` linear between samples; its
Jacobian ``F`` is propagated through the four stages (exact derivative of the RK4 map).
The update is the Joseph form, as filterpy's ``ExtendedKalmanFilter.update``, followed by
symmetrising ``P`` (both implementations do it).

Two implementations of the same filter:

- :class:`JointEKF`: compiled with numba (one predict+update per sample, or a whole record
  in one compiled loop). Usable online, step by step.
- :class:`FilterpyJointEKF`: the same model driven by filterpy's ``ExtendedKalmanFilter``;
  the reference the fast one is tested against (equal to 1e-9).

Shapes: state (9,), covariance (9, 9), measurement scalar [N], input scalar [m].
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from ..params import MountParams

__all__ = [
    "N_STATE",
    "PARAM_NAMES",
    "JointModel",
    "JointEKF",
    "FilterpyJointEKF",
    "EKFHistory",
    "rk4_step",
    "measurement",
    "observer_step",
    "observer_matrices",
    "linear_observer_step",
    "observer_gains",
    "gain_observer_step",
]

N_STATE = 9
N_SLUG = 4
#: Order of the log-parameters in the state, after the four slug states.
PARAM_NAMES = ("c_1", "k_1", "c_2", "k_2", "k_p")


@dataclass(frozen=True)
class JointModel:
    """Known constants of the joint model and the scale of the log-parameters.

    Attributes:
        consts: (11,) ``[k_r, A_p, A_1, A_2, m_1, m_2, p0_c1, p0_k1, p0_c2, p0_k2, p0_kp]``:
            the known parameters, then the reference values ``p0`` of the unknowns.
    """

    consts: np.ndarray

    @classmethod
    def of(cls, known: MountParams, reference: MountParams | None = None) -> JointModel:
        """From the known parameters of ``known`` and the unknowns of ``reference``
        (default: ``known``'s own) as the scale ``p0``."""
        ref = reference or known
        c = [known.k_r, known.A_p, known.A_1, known.A_2, known.m_1, known.m_2]
        c += [getattr(ref, name) for name in PARAM_NAMES]
        return cls(np.array(c, dtype=float))

    def params(self, theta: np.ndarray) -> dict[str, float]:
        """Unknown parameters ``p0 exp(theta)`` by name."""
        return {n: float(self.consts[6 + i] * math.exp(theta[i])) for i, n in enumerate(PARAM_NAMES)}

    def mount(self, theta: np.ndarray) -> MountParams:
        """A full :class:`MountParams` with the known values and ``p0 exp(theta)``."""
        c = self.consts
        known = dict(k_r=c[0], A_p=c[1], A_1=c[2], A_2=c[3], m_1=c[4], m_2=c[5])
        return MountParams.from_mapping({**known, **self.params(theta)}, "JointModel.mount")


# ----------------------------------------------------------------- compiled model pieces


@njit(cache=True)
def _slug_rates(z, x, fa, par, c, f, Jp):
    """Slug-state rates ``f`` (4,) and their derivative ``Jp`` (4, 5) in the log-parameters.

    ``x`` engine displacement [m], ``fa`` air force on slug 2 [N] (paper Eq. 5).
    ``par = [c_1, k_1, c_2, k_2, k_p]`` (values, not logs). Rows 0 and 2 of ``Jp`` are zero.
    """
    Ap, A1, A2, m1, m2 = c[1], c[2], c[3], c[4], c[5]
    c1, k1, c2, k2, kp = par[0], par[1], par[2], par[3], par[4]
    P = kp * (x / Ap - (A1 * z[0] + A2 * z[2]) / (Ap * Ap))
    f[0] = z[1]
    f[1] = (-k1 * z[0] - c1 * z[1] + A1 * P) / m1
    f[2] = z[3]
    f[3] = (-k2 * z[2] - c2 * z[3] + A2 * P - fa) / m2
    Jp[:, :] = 0.0
    Jp[1, 0] = -c1 * z[1] / m1
    Jp[1, 1] = -k1 * z[0] / m1
    Jp[1, 4] = A1 * P / m1
    Jp[3, 2] = -c2 * z[3] / m2
    Jp[3, 3] = -k2 * z[2] / m2
    Jp[3, 4] = A2 * P / m2


@njit(cache=True)
def _slug_jacobian(par, c, Js):
    """``d rates / d z`` (4, 4): constant over a step (the slugs are linear in z)."""
    Ap, A1, A2, m1, m2 = c[1], c[2], c[3], c[4], c[5]
    c1, k1, c2, k2, kp = par[0], par[1], par[2], par[3], par[4]
    dP1 = -kp * A1 / (Ap * Ap)
    dP2 = -kp * A2 / (Ap * Ap)
    Js[:, :] = 0.0
    Js[0, 1] = 1.0
    Js[1, 0] = (-k1 + A1 * dP1) / m1
    Js[1, 1] = -c1 / m1
    Js[1, 2] = A1 * dP2 / m1
    Js[2, 3] = 1.0
    Js[3, 0] = A2 * dP1 / m2
    Js[3, 2] = (-k2 + A2 * dP2) / m2
    Js[3, 3] = -c2 / m2


@njit(cache=True)
def _rk4(xi, x0, x1, f0, f1, dt, c, out, M):
    """One RK4 step ``xi -> out`` with inputs linear from ``(x0, f0)`` to ``(x1, f1)``
    (engine displacement [m], air force [N]).

    ``M`` (4, 9) receives rows 0-3 of the step's Jacobian ``F = d out / d xi``; rows 4-8 of
    ``F`` are those of the identity (the parameters are constant), so only ``M`` is formed.
    Each stage's derivative is propagated exactly (forward mode through the four stages).
    """
    par = np.empty(5)
    for j in range(5):
        par[j] = c[6 + j] * math.exp(xi[4 + j])
        out[4 + j] = xi[4 + j]
    Js = np.empty((4, 4))
    _slug_jacobian(par, c, Js)
    Jp = np.empty((4, 5))
    f = np.empty(4)
    z = np.empty(4)
    D = np.zeros((4, 9))  # d(stage slug state)/d xi
    dk = np.empty((4, 9))  # d(stage rate)/d xi
    acc_f = np.zeros(4)
    acc_d = np.zeros((4, 9))
    xm = 0.5 * (x0 + x1)
    fm = 0.5 * (f0 + f1)
    weights = (1.0, 2.0, 2.0, 1.0)
    steps = (0.0, 0.5, 0.5, 1.0)
    inputs = (x0, xm, xm, x1)
    forces = (f0, fm, fm, f1)
    for s in range(4):
        a = steps[s] * dt
        # Stage state z = xi[:4] + a k_prev and D = [I 0] + a dk_prev.
        for i in range(4):
            z[i] = xi[i] + (a * f[i] if s > 0 else 0.0)
            for j in range(9):
                D[i, j] = (1.0 if i == j else 0.0) + (a * dk[i, j] if s > 0 else 0.0)
        _slug_rates(z, inputs[s], forces[s], par, c, f, Jp)
        # dk = Js D + [0 Jp]
        for i in range(4):
            for j in range(9):
                v = 0.0
                for m in range(4):
                    v += Js[i, m] * D[m, j]
                if j >= 4:
                    v += Jp[i, j - 4]
                dk[i, j] = v
        w = weights[s]
        for i in range(4):
            acc_f[i] += w * f[i]
            for j in range(9):
                acc_d[i, j] += w * dk[i, j]
    for i in range(4):
        out[i] = xi[i] + dt / 6.0 * acc_f[i]
        for j in range(9):
            M[i, j] = (1.0 if i == j else 0.0) + dt / 6.0 * acc_d[i, j]


@njit(cache=True)
def _measurement(xi, x, c, H):
    """``F_T = (k_r + k_p) x - (k_p/A_p)(A_1 x_1 + A_2 x_2)`` and its row Jacobian ``H``."""
    kr, Ap, A1, A2 = c[0], c[1], c[2], c[3]
    kp = c[10] * math.exp(xi[8])
    S = A1 * xi[0] + A2 * xi[2]
    H[:] = 0.0
    H[0] = -kp * A1 / Ap
    H[2] = -kp * A2 / Ap
    H[8] = kp * (x - S / Ap)
    return (kr + kp) * x - kp * S / Ap


@njit(cache=True)
def _symmetrize(P):
    """Make ``P`` exactly symmetric in place (the mean of it and its transpose)."""
    n = P.shape[0]
    for i in range(n):
        for j in range(i + 1, n):
            v = 0.5 * (P[i, j] + P[j, i])
            P[i, j] = v
            P[j, i] = v


@njit(cache=True)
def _ekf_step(xi, P, x0, x1, f0, f1, y, dt, c, Q, R):
    """Predict over ``[x0, x1]`` (air force ``f0 -> f1``) and update with ``y``, in place.

    Returns (innovation, S).

    Exactly the textbook EKF with the Joseph update (as filterpy's), computed with the
    structure of ``F`` (identity below row 4) and ``H`` (three non-zeros):
    ``F P F^T`` only changes the slug rows and columns, and ``(I - K H) P (I - K H)^T`` is
    two rank-one corrections.
    """
    n = 9
    xp = np.empty(n)
    M = np.empty((4, n))
    _rk4(xi, x0, x1, f0, f1, dt, c, xp, M)
    # Pp = F P F^T + Q with F = [[M], [0 I]]
    MP = np.empty((4, n))
    for i in range(4):
        for j in range(n):
            v = 0.0
            for m in range(n):
                v += M[i, m] * P[m, j]
            MP[i, j] = v
    Pp = P.copy()
    for i in range(4):
        for j in range(4):
            v = 0.0
            for m in range(n):
                v += MP[i, m] * M[j, m]
            Pp[i, j] = v
        for j in range(4, n):
            Pp[i, j] = MP[i, j]
            Pp[j, i] = MP[i, j]
    for i in range(n):
        for j in range(n):
            Pp[i, j] += Q[i, j]
    H = np.empty(n)
    h = _measurement(xp, x1, c, H)
    PHt = np.empty(n)
    for i in range(n):
        PHt[i] = Pp[i, 0] * H[0] + Pp[i, 2] * H[2] + Pp[i, 8] * H[8]
    S = PHt[0] * H[0] + PHt[2] * H[2] + PHt[8] * H[8] + R
    K = PHt / S
    innov = y - h
    for i in range(n):
        xi[i] = xp[i] + K[i] * innov
    # A = I - K H;  A Pp = Pp - K (H Pp);  (A Pp) A^T = (A Pp) - ((A Pp) H^T) K^T
    HP = np.empty(n)
    for j in range(n):
        HP[j] = H[0] * Pp[0, j] + H[2] * Pp[2, j] + H[8] * Pp[8, j]
    AP = np.empty((n, n))
    for i in range(n):
        for j in range(n):
            AP[i, j] = Pp[i, j] - K[i] * HP[j]
    APH = np.empty(n)
    for i in range(n):
        APH[i] = AP[i, 0] * H[0] + AP[i, 2] * H[2] + AP[i, 8] * H[8]
    for i in range(n):
        for j in range(n):
            P[i, j] = AP[i, j] - APH[i] * K[j] + R * K[i] * K[j]
    # Keep P exactly symmetric: left alone, its rounding asymmetry grows step by step on
    # long records (by 1e-3 relative within 7,000 samples of a sweep) until P is indefinite.
    _symmetrize(P)
    return innov, S


@njit(cache=True)
def observer_step(xi, P4, x0, x1, f0, f1, y, dt, c, Q4, R):
    """The joint EKF with its parameters known and held: the slug block alone, in place.

    ``xi`` (9,) keeps the log-parameters (unchanged here), ``P4`` (4, 4) is the slug
    covariance, ``Q4`` (4, 4) its process noise. With a zero parameter covariance the joint
    filter never moves the parameters and its slug block evolves exactly like this, so this
    is the same filter at a quarter of the cost (``tests/test_ekf.py`` holds them equal).
    It is the environments' online observer. Returns (innovation [N], S [N^2]).
    """
    xp = np.empty(9)
    M = np.empty((4, 9))
    _rk4(xi, x0, x1, f0, f1, dt, c, xp, M)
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


def observer_matrices(consts: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The RK4 step of the joint filter with its parameters held, as the linear map it is.

    With known parameters the slug dynamics are linear, so the RK4 step of :func:`_rk4` is
    ``z' = Fz z + G [x0, x1, f0, f1]`` exactly; this evaluates ``Fz`` (4, 4) and ``G`` (4, 4)
    from it (on unit vectors) and the measurement row: ``F_T = h_x x + H4 . z``. Returns
    ``(Fz, G, HH)`` with ``HH = [h_x, H4...]`` (5,).
    """
    Fz = np.empty((4, 4))
    G = np.empty((4, 4))
    zero = np.zeros(N_STATE)
    for j in range(4):
        e = zero.copy()
        e[j] = 1.0
        Fz[:, j] = rk4_step(e, 0.0, 0.0, dt, consts)[0][:4]
    for j, (x0, x1, f0, f1) in enumerate(np.eye(4)):
        G[:, j] = rk4_step(zero, x0, x1, dt, consts, f0, f1)[0][:4]
    h0, H = measurement(zero, 1.0, consts)
    return Fz, G, np.array([h0, H[0], H[1], H[2], H[3]])


@njit(cache=True)
def linear_observer_step(z, P4, x0, x1, f0, f1, y, Fz, G, HH, Q4, R, w):
    """:func:`observer_step` with the step as a precomputed linear map (same numbers to
    rounding, ``tests/test_ekf.py``), allocation-free: ``w`` is a (4, 13) workspace.

    ``z`` (4,) slug state and ``P4`` (4, 4) covariance are updated in place. Returns
    (innovation [N], S [N^2]).
    """
    zp = w[:, 0]
    Pp = w[:, 1:5]
    T = w[:, 5:9]
    PHt = w[:, 9]
    K = w[:, 10]
    AH = w[:, 11]
    HP = w[:, 12]
    for i in range(4):
        v = G[i, 0] * x0 + G[i, 1] * x1 + G[i, 2] * f0 + G[i, 3] * f1
        for j in range(4):
            v += Fz[i, j] * z[j]
        zp[i] = v
    for i in range(4):  # T = Fz P
        for j in range(4):
            v = 0.0
            for m in range(4):
                v += Fz[i, m] * P4[m, j]
            T[i, j] = v
    for i in range(4):  # Pp = T Fz^T + Q
        for j in range(4):
            v = Q4[i, j]
            for m in range(4):
                v += T[i, m] * Fz[j, m]
            Pp[i, j] = v
    h = HH[0] * x1
    for i in range(4):
        h += HH[1 + i] * zp[i]
    S = R
    for i in range(4):
        v = 0.0
        for j in range(4):
            v += Pp[i, j] * HH[1 + j]
        PHt[i] = v
        S += HH[1 + i] * v
    innov = y - h
    for i in range(4):
        K[i] = PHt[i] / S
        z[i] = zp[i] + K[i] * innov
    for j in range(4):
        v = 0.0
        for m in range(4):
            v += HH[1 + m] * Pp[m, j]
        HP[j] = v
    for i in range(4):  # A Pp = Pp - K (H Pp), kept in T
        for j in range(4):
            T[i, j] = Pp[i, j] - K[i] * HP[j]
    for i in range(4):
        v = 0.0
        for m in range(4):
            v += T[i, m] * HH[1 + m]
        AH[i] = v
    for i in range(4):
        for j in range(4):
            P4[i, j] = T[i, j] - AH[i] * K[j] + R * K[i] * K[j]
    _symmetrize(P4)
    return innov, S


def observer_gains(Fz, G, HH, Q4, R, P0, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Kalman gains (n, 4) and innovation variances (n,) of the first ``n`` updates.

    With the parameters held the observer is a linear Kalman filter whose covariance
    recursion does not depend on the data, so every env started from ``P0`` has the same
    sequence of gains. This runs :func:`linear_observer_step` itself ``n`` times (on zero
    data) and records them: :func:`gain_observer_step` with these gains is the same filter.
    """
    z = np.zeros(4)
    P = np.array(P0, dtype=float)
    w = np.empty((4, 13))
    K = np.empty((n, 4))
    S = np.empty(n)
    for t in range(n):
        _, S[t] = linear_observer_step(z, P, 0.0, 0.0, 0.0, 0.0, 0.0, Fz, G, HH, Q4, R, w)
        K[t] = w[:, 10]
    return K, S


@njit(cache=True)
def gain_observer_step(z, x0, x1, f0, f1, y, Fz, G, HH, K):
    """One observer update with a precomputed gain ``K`` (4,) (see :func:`observer_gains`).

    ``z`` (4,) is updated in place; returns the innovation [N]. Allocation-free.
    """
    z0, z1, z2, z3 = z[0], z[1], z[2], z[3]
    for i in range(4):
        z[i] = (
            G[i, 0] * x0 + G[i, 1] * x1 + G[i, 2] * f0 + G[i, 3] * f1
            + Fz[i, 0] * z0 + Fz[i, 1] * z1 + Fz[i, 2] * z2 + Fz[i, 3] * z3
        )
    h = HH[0] * x1 + HH[1] * z[0] + HH[2] * z[1] + HH[3] * z[2] + HH[4] * z[3]
    innov = y - h
    for i in range(4):
        z[i] += K[i] * innov
    return innov


@njit(cache=True)
def _ekf_run(xi, P, xs, ys, dt, c, Q, R, hist_xi, hist_sd, hist_innov, hist_S):
    """Run the filter over a record; sample 0 only sets the start. Stops at a fault.

    Returns the number of samples processed (``len(xs)`` unless the filter diverged).
    """
    T = xs.size
    n = xi.size
    hist_xi[0, :] = xi
    for i in range(n):
        hist_sd[0, i] = math.sqrt(max(P[i, i], 0.0))
    hist_innov[0] = 0.0
    hist_S[0] = 0.0
    for k in range(1, T):
        innov, S = _ekf_step(xi, P, xs[k - 1], xs[k], 0.0, 0.0, ys[k], dt, c, Q, R)
        ok = math.isfinite(innov) and S > 0.0
        for i in range(n):
            if not (math.isfinite(xi[i]) and P[i, i] >= 0.0 and math.isfinite(P[i, i])):
                ok = False
            hist_xi[k, i] = xi[i]
            hist_sd[k, i] = math.sqrt(max(P[i, i], 0.0))
        hist_innov[k] = innov
        hist_S[k] = S
        if not ok:
            return k + 1
    return T


def rk4_step(xi, x0, x1, dt, consts, f0=0.0, f1=0.0):
    """Python entry to the compiled RK4 step: returns ``(xi_next, F)``, ``F`` (9, 9)."""
    out = np.empty(N_STATE)
    M = np.empty((4, N_STATE))
    _rk4(np.asarray(xi, dtype=float), float(x0), float(x1), float(f0), float(f1), float(dt), consts, out, M)
    F = np.eye(N_STATE)
    F[:4] = M
    return out, F


def measurement(xi, x, consts):
    """Python entry to the compiled measurement: returns ``(F_T, H)`` with ``H`` shape (9,)."""
    H = np.empty(N_STATE)
    h = _measurement(np.asarray(xi, dtype=float), float(x), consts, H)
    return h, H


# ----------------------------------------------------------------- the filters


@dataclass
class EKFHistory:
    """What a run over a record leaves: per sample (T rows; sample 0 is the start).

    Attributes:
        xi: (T, 9) state estimates.
        sd: (T, 9) their standard deviations (sqrt of the covariance diagonal).
        innovation: (T,) ``F_T`` measured minus predicted [N].
        S: (T,) innovation variance [N^2].
        n_ok: samples processed before a fault (``T`` when none).
    """

    xi: np.ndarray
    sd: np.ndarray
    innovation: np.ndarray
    S: np.ndarray
    n_ok: int


class JointEKF:
    """The joint EKF, compiled: ``step`` for online use, ``run`` for a whole record.

    Arguments:

    ========  ===========  ============================================================
    name      shape        meaning
    ========  ===========  ============================================================
    model     JointModel   known constants and the scale of the log-parameters
    dt        scalar       sample interval [s]
    xi0       (9,)         initial state
    P0        (9, 9)       initial covariance
    Q         (9, 9)       process noise per step
    R         scalar       measurement noise variance [N^2]
    ========  ===========  ============================================================
    """

    def __init__(self, model: JointModel, dt: float, xi0, P0, Q, R: float):
        self.model = model
        self.dt = float(dt)
        self.xi = np.array(xi0, dtype=float).reshape(N_STATE)
        self.P = np.array(P0, dtype=float).reshape(N_STATE, N_STATE)
        self.Q = np.array(Q, dtype=float).reshape(N_STATE, N_STATE)
        self.R = float(R)

    def set_covariance(self, P) -> None:
        """Replace the covariance (e.g. to release parameters held during a burn-in)."""
        self.P[:, :] = np.asarray(P, dtype=float)

    def step(
        self, x_prev: float, x_now: float, y_now: float, f_prev: float = 0.0, f_now: float = 0.0
    ) -> float:
        """One predict (inputs linear ``x_prev -> x_now`` [m] and air force ``f_prev ->
        f_now`` [N]) and update with the measured ``F_T`` ``y_now`` [N].

        Returns the innovation [N].
        """
        innov, _ = _ekf_step(
            self.xi, self.P, float(x_prev), float(x_now), float(f_prev), float(f_now),
            float(y_now), self.dt, self.model.consts, self.Q, self.R,
        )
        return innov

    def run(self, x: np.ndarray, y: np.ndarray) -> EKFHistory:
        """Filter a whole record (input ``x`` [m], measurement ``y`` [N], both (T,))."""
        x = np.ascontiguousarray(x, dtype=float)
        y = np.ascontiguousarray(y, dtype=float)
        T = x.size
        hist = EKFHistory(np.zeros((T, N_STATE)), np.zeros((T, N_STATE)), np.zeros(T), np.zeros(T), T)
        hist.n_ok = int(
            _ekf_run(self.xi, self.P, x, y, self.dt, self.model.consts, self.Q, self.R,
                     hist.xi, hist.sd, hist.innovation, hist.S)
        )
        return hist


class FilterpyJointEKF:
    """The same filter on filterpy's ``ExtendedKalmanFilter`` (the reference).

    Same arguments as :class:`JointEKF`. The nonlinear prediction overrides filterpy's
    ``predict_x`` and sets ``F`` there; filterpy does the covariance algebra.
    """

    def __init__(self, model: JointModel, dt: float, xi0, P0, Q, R: float):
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
        return self._f.x[:, 0].copy()

    @property
    def P(self) -> np.ndarray:
        return self._f.P.copy()

    def set_covariance(self, P) -> None:
        self._f.P = np.array(P, dtype=float)

    def step(
        self, x_prev: float, x_now: float, y_now: float, f_prev: float = 0.0, f_now: float = 0.0
    ) -> float:
        consts = self.model.consts
        self._f.predict(u=(float(x_prev), float(x_now), float(f_prev), float(f_now)))
        # Column shapes throughout, as filterpy expects ((1, 1) measurement and prediction).
        self._f.update(
            np.array([[float(y_now)]]),
            HJacobian=lambda s: measurement(s[:, 0], x_now, consts)[1].reshape(1, -1),
            Hx=lambda s: np.array([[measurement(s[:, 0], x_now, consts)[0]]]),
        )
        # As the compiled filter does: keep P symmetric (see _ekf_step).
        self._f.P = 0.5 * (self._f.P + self._f.P.T)
        return float(self._f.y[0, 0])

    def run(self, x: np.ndarray, y: np.ndarray) -> EKFHistory:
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
