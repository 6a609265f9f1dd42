"""The paper's identification method, reproduced (Turnip, Hong & Park 2009, Sec. 3, Eqs. 10-21).

One augmented extended Kalman filter per orifice ``i = 1, 2`` with state (paper Eqs. 10-13)::

    z_i = [x_i, x_i', c_i, k_i]          (c_i, k_i as random-walk states)

driven by the input ``u_i = A_i P / m_i``, where ``P = (F_T - k_r x) / A_p`` (Eq. 1) comes from
the MEASURED dynamic ``x`` and ``F_T``, and observing the slug displacement (Eq. 20)::

    y_i = x_i + v_i

The prediction is the paper's explicit-Euler map, Eq. (21), with its sign typo fixed (the
``x_i`` term of ``z_2^k`` is ``-(T z_4 / m_i) z_1``: the slug's spring force is ``-k_i x_i``)::

    z1' = z1 + T z2
    z2' = z2 + T (-(z4/m_i) z1 - (z3/m_i) z2 + A_i P^{k-1} / m_i)
    z3' = z3,   z4' = z4

The filter is filterpy's :class:`~filterpy.kalman.ExtendedKalmanFilter` (this module is the
reproduction, not a fast path): :meth:`_SlugEKF.predict_x` evaluates the nonlinear Euler step and
sets ``self.F`` to its Jacobian at the current state, which ``predict()`` then uses for the
covariance; ``update()`` is filterpy's Joseph-form update.

``k_p`` then follows from Eqs. (2)-(3) by least squares over the record (after the filters'
initial transient): with the estimated slugs, ``x_p = (A_1 x̂_1 + A_2 x̂_2) / A_p`` and
``-P A_p = k_p (x_p - x)``, so ``k_p = -A_p Σ P (x_p - x) / Σ (x_p - x)^2``.

Choices (all stated, none hidden)
---------------------------------
- Initial state: ``x_i`` from the first measurement, ``x_i' = 0``; parameters at the guess of
  ``initial``. ``P0 = diag(var(x_i), var(Δx_i/T), (rel_sigma0 c_i0)^2, (rel_sigma0 k_i0)^2)``.
- Measurement noise ``R = (meas_rel_noise * rms(x_i))^2``. The rig's ``x_i`` is the simulated,
  noise-free slug motion (a real rig cannot measure it, so this method only runs on
  virtual-rig records); it is taken as measured with 0.1 % noise by default.
- Process noise: only on the slug velocity, ``Q_22 = (T A_i sigma_P / m_i)^2``, the noise the
  measured pressure carries into the input (the paper's ``w_i``, Eq. 18). ``sigma_P`` is
  estimated from the record itself: for white noise on a smooth signal
  ``var(Δ² P) ≈ 6 sigma_P^2``. The parameters get no process noise (``Q = 0``: constant
  parameters, the filter then behaves like recursive least squares).
- ``k_p``'s 1-sigma is the ordinary least-squares one, ``s / sqrt(Σ (x_p - x)^2)`` with ``s``
  the RMS residual of ``-P A_p - k_p (x_p - x)`` (white-residual assumption).
- The sigma of ``c_i, k_i`` is the filter's own final covariance. It knows nothing of the
  Euler bias below, so on fast excitations it is overconfident.

The Euler bias (measured, not corrected)
----------------------------------------
The explicit-Euler map is not the continuous slug equation, so the parameter values that make
it fit sampled data are biased. For a sine of angular frequency ``w`` the Euler difference
equation ``m (q-1)^2/T^2 + c'(q-1)/T + k' = -m w^2 + j w c + k`` (``q = e^{jwT}``) gives to first
order in ``T``::

    c_i' ≈ c_i + m_i w^2 T,         k_i' ≈ k_i + c_i w^2 T / 2

(at the slug's resonance ``m_i w^2`` is its total stiffness, so this is the classical
"explicit Euler adds ``k T``-type numerical damping" that the filter has to cancel).
:func:`euler_bias` gives the exact single-frequency values. At the paper's idle (25 Hz) and
10 kHz sampling this is +10.5 % on ``c_1``, +2.6 % on ``c_2``, +3 % on ``k_1`` (the filter
lands there: measured +9.6 ... +12 %, +2.3 ... +3.2 %); on a 5-200 Hz multisine, where
``m_i w^2 T`` grows with frequency, the EKF's ``c_1, c_2`` came out +21 ... +23 % and +15 %
high (``k_i`` within 2 %). :func:`measure_euler_bias` measures it on any record, and
``notes`` reports it. It is the paper's scheme, so it is kept, not corrected. ``k_p`` is not
affected: it only needs the slug displacements, which the filter tracks closely whatever the
parameter bias.

Divergence (non-finite state or covariance, a non-positive ``c_i``/``k_i`` or one beyond 100x
its initial guess) raises :class:`~mount_env.estimation.result.IdentificationError` naming the
orifice, the sample and time, and what happened; no numbers are returned from a diverged run.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from filterpy.kalman import ExtendedKalmanFilter

from ..params import MountParams
from .result import IdentificationError

__all__ = [
    "PaperEstimate",
    "run_paper_method",
    "euler_bias",
    "measure_euler_bias",
    "pressure_noise_sigma",
]

#: Parameters the method identifies, in the order of ``params``.
PARAM_NAMES = ("c_1", "k_1", "c_2", "k_2", "k_p")
#: An estimate beyond this multiple of its initial guess counts as runaway.
RUNAWAY_FACTOR = 100.0
#: Fraction of the record skipped (filter transient) in the k_p fit and the bias figures.
SKIP_FRACTION = 0.1


@dataclass
class PaperEstimate:
    """What :func:`run_paper_method` returns (SI units; T = number of samples).

    Attributes:
        params: ``c_1, k_1, c_2, k_2, k_p`` -> estimate.
        sigma: same keys -> 1-sigma; ``c_i, k_i`` from the final EKF covariance, ``k_p`` from
            the least-squares residual.
        slug_est: (T, 4) filtered ``[x_1, x_1', x_2, x_2']`` [m, m/s, m, m/s].
        trace_values: ``c_1, k_1, c_2, k_2, k_p`` -> (T,) estimate after each sample
            (``k_p``: constant array, the final value).
        trace_sigma: same keys -> (T,) 1-sigma over time (``k_p``: constant).
        notes: one-line remarks (assumptions, the Euler bias).
    """

    params: dict[str, float]
    sigma: dict[str, float]
    slug_est: np.ndarray
    trace_values: dict[str, np.ndarray]
    trace_sigma: dict[str, np.ndarray]
    notes: list[str] = field(default_factory=list)

    @property
    def x_1(self) -> np.ndarray:
        """(T,) estimated slug-1 displacement [m]."""
        return self.slug_est[:, 0]

    @property
    def x_2(self) -> np.ndarray:
        """(T,) estimated slug-2 displacement [m]."""
        return self.slug_est[:, 2]


class _SlugEKF(ExtendedKalmanFilter):
    """filterpy EKF for one orifice with the Euler map of Eq. (21) as its prediction.

    State ``self.x`` is a (4, 1) column ``[x_i, x_i', c_i, k_i]``; the control ``u`` passed
    to :meth:`predict` is the scalar ``A_i P^{k-1} / m_i`` [m/s^2].
    """

    def __init__(self, m: float, T: float, typo: bool = False):
        super().__init__(dim_x=4, dim_z=1)
        self.m = float(m)
        self.T = float(T)
        # The paper's printed Eq. (21) has +(T z4/m) z1; the physics (Eq. 15) has the minus.
        self.sign = 1.0 if typo else -1.0

    def predict_x(self, u=0.0):
        z1, z2, z3, z4 = self.x[:, 0]
        T, m, s = self.T, self.m, self.sign
        # Jacobian of the Euler map at the current (posterior) state, used by predict().
        self.F = np.array(
            [
                [1.0, T, 0.0, 0.0],
                [s * T * z4 / m, 1.0 - T * z3 / m, -T * z2 / m, s * T * z1 / m],
                [0.0, 0.0, 1.0, 0.0],
                [0.0, 0.0, 0.0, 1.0],
            ]
        )
        self.x = np.array(
            [
                [z1 + T * z2],
                [z2 + T * (s * z4 * z1 / m - z3 * z2 / m + u)],
                [z3],
                [z4],
            ]
        )


_H = np.array([[1.0, 0.0, 0.0, 0.0]])


def _h_jacobian(x: np.ndarray) -> np.ndarray:
    return _H


def _hx(x: np.ndarray) -> np.ndarray:
    return x[:1, :1]  # shape (1, 1), like z: keeps x + K @ y a (4, 1) column


def pressure_noise_sigma(P: np.ndarray) -> float:
    """White-noise 1-sigma of a smooth signal's samples from its second difference [unit of P].

    ``var(Δ² n) = 6 sigma^2`` for white ``n``; a signal well below Nyquist adds little.
    """
    d2 = np.diff(np.asarray(P, dtype=float), 2)
    if d2.size == 0:
        return 0.0
    scale = float(np.max(np.abs(d2)))  # scaled, so that huge signals do not overflow
    if not (np.isfinite(scale) and scale > 0):
        return scale if scale > 0 else 0.0
    return float(scale * np.sqrt(np.mean((d2 / scale) ** 2) / 6.0))


def euler_bias(m: float, c: float, k: float, f: float, T: float) -> tuple[float, float]:
    """The ``(c', k')`` that make the Euler map of Eq. (21) exact for a sine of ``f`` [Hz].

    Solves ``m (q-1)^2/T^2 + c' (q-1)/T + k' = -m w^2 + j w c + k`` with ``q = exp(j w T)``
    (two real equations, two unknowns). To first order in ``T``:
    ``c' = c + m w^2 T``, ``k' = k + c w^2 T / 2``.
    """
    w = 2.0 * math.pi * f
    # (q - 1) / T with q = exp(j w T), written so that it stays accurate for small w T
    a = complex(-2.0 * math.sin(0.5 * w * T) ** 2, math.sin(w * T)) / T
    rhs = complex(-m * w * w + k, w * c) - m * a * a
    # c' a + k' = rhs  with c', k' real
    c_eff = rhs.imag / a.imag
    k_eff = rhs.real - c_eff * a.real
    return float(c_eff), float(k_eff)


def _check_1d(name: str, a, n: int | None) -> np.ndarray:
    a = np.asarray(a, dtype=float)
    if a.ndim != 1:
        raise ValueError(f"{name}: expected a 1-D array, got shape {a.shape}")
    if n is not None and a.size != n:
        raise ValueError(f"{name}: expected {n} samples like x, got {a.size}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name}: contains non-finite values")
    return a


def _run_orifice(
    i: int,
    y: np.ndarray,
    u: np.ndarray,
    m: float,
    T: float,
    c0: float,
    k0: float,
    sigma_u: float,
    rel_sigma0: float,
    meas_rel_noise: float,
    typo: bool,
    progress: Callable[[float], None] | None,
    done: float,
    share: float,
):
    """Filter one orifice's record; returns (states (N, 4), 1-sigma (N, 4))."""
    N = y.size
    ekf = _SlugEKF(m, T, typo=typo)
    vel = np.diff(y) / T
    ekf.x = np.array([[y[0]], [0.0], [c0], [k0]])
    ekf.P = np.diag(
        [
            max(float(np.var(y)), 1e-30),
            max(float(np.var(vel)) if vel.size else 0.0, 1e-30),
            (rel_sigma0 * c0) ** 2,
            (rel_sigma0 * k0) ** 2,
        ]
    )
    # numpy scalars (not Python floats): overflow gives inf, caught below, not OverflowError
    rms_y = np.sqrt(np.mean(y**2))
    ekf.R = np.array([[max((meas_rel_noise * rms_y) ** 2, 1e-300)]])
    ekf.Q = np.zeros((4, 4))
    ekf.Q[1, 1] = (np.float64(T) * sigma_u) ** 2
    states = np.empty((N, 4))
    sds = np.empty((N, 4))
    every = max(N // 50, 1)
    z = np.empty((1, 1))
    for k in range(N):
        try:
            if k > 0:
                ekf.predict(u=u[k - 1])  # Eq. (21): z^k from z^{k-1} and P^{k-1}
            z[0, 0] = y[k]
            ekf.update(z, _h_jacobian, _hx)
        except (np.linalg.LinAlgError, ValueError):
            # scipy's inv refuses a non-finite S (ValueError) or a singular one (LinAlgError)
            raise IdentificationError(
                f"paper EKF, orifice {i}: diverged at sample {k} (t = {k * T:.6g} s): "
                "innovation covariance is not finite or singular"
            ) from None
        xs = ekf.x[:, 0]
        Pd = np.diag(ekf.P)
        what = None
        if not (np.all(np.isfinite(xs)) and np.all(np.isfinite(ekf.P))):
            what = "state or covariance is not finite"
        elif np.any(Pd < 0):
            what = "covariance lost positivity"
        elif not xs[2] > 0:
            what = f"c_{i} estimate {xs[2]:.4g} N s/m is not positive"
        elif not xs[3] > 0:
            what = f"k_{i} estimate {xs[3]:.4g} N/m is not positive"
        elif xs[2] > RUNAWAY_FACTOR * c0:
            what = f"c_{i} estimate {xs[2]:.4g} N s/m ran away (> {RUNAWAY_FACTOR:g}x the guess {c0:.4g})"
        elif xs[3] > RUNAWAY_FACTOR * k0:
            what = f"k_{i} estimate {xs[3]:.4g} N/m ran away (> {RUNAWAY_FACTOR:g}x the guess {k0:.4g})"
        if what is not None:
            raise IdentificationError(
                f"paper EKF, orifice {i}: diverged at sample {k} (t = {k * T:.6g} s): {what}"
            )
        states[k] = xs
        sds[k] = np.sqrt(Pd)
        if progress is not None and k % every == 0:
            progress(done + share * k / N)
    return states, sds


def run_paper_method(
    x: np.ndarray,
    F_T: np.ndarray,
    x_1: np.ndarray,
    x_2: np.ndarray,
    dt: float,
    initial: MountParams,
    *,
    rel_sigma0: float = 0.5,
    meas_rel_noise: float = 1e-3,
    progress: Callable[[float], None] | None = None,
    _typo: bool = False,
) -> PaperEstimate:
    """Identify ``c_1, k_1, c_2, k_2`` (two EKFs, Eq. 21) and ``k_p`` (Eqs. 2-3, least squares).

    Arguments:
        x: (T,) measured dynamic engine displacement [m] (mean / static deflection removed).
        F_T: (T,) measured dynamic transmitted force [N] (preload removed).
        x_1, x_2: (T,) slug displacements [m] from a virtual-rig record (its noise-free
            truth columns), the measurements ``y_i`` of Eq. (20).
        dt: sample interval ``T`` [s].
        initial: known ``k_r, A_p, A_1, A_2, m_1, m_2`` and the initial guesses of
            ``c_1, k_1, c_2, k_2, k_p`` (``k_p``'s guess is not used: it comes from least
            squares).
        rel_sigma0: initial 1-sigma of each parameter state, relative to its guess.
        meas_rel_noise: measurement 1-sigma of ``x_i`` relative to its RMS (an assumption:
            the simulated slug signal is taken as measured with this noise).
        progress: optional ``callable(fraction)``, called now and then with 0 ... 1.
        _typo: private; use the paper's printed ``+(T z4/m_i) z1`` (wrong sign) in Eq. (21).
            Only for demonstrating that the fix matters.

    Returns:
        A :class:`PaperEstimate`.

    Raises:
        IdentificationError: a filter diverged or ran away (which orifice, when, what), or
            the record cannot support the ``k_p`` fit.
        ValueError: inputs of the wrong shape or non-finite.
    """
    x = _check_1d("x", x, None)
    N = x.size
    F_T = _check_1d("F_T", F_T, N)
    y1 = _check_1d("x_1", x_1, N)
    y2 = _check_1d("x_2", x_2, N)
    if N < 10:
        raise ValueError(f"x: {N} samples, expected at least 10")
    if not (np.isfinite(dt) and dt > 0):
        raise ValueError(f"dt: got {dt!r}, expected a positive finite step (s)")
    if not (np.isfinite(rel_sigma0) and rel_sigma0 > 0):
        raise ValueError(f"rel_sigma0: got {rel_sigma0!r}, expected a positive number")
    if not (np.isfinite(meas_rel_noise) and meas_rel_noise > 0):
        raise ValueError(f"meas_rel_noise: got {meas_rel_noise!r}, expected a positive number")
    p = initial
    T = float(dt)
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        P = (F_T - p.k_r * x) / p.A_p  # Eq. (1), from the measured signals
        sigma_P = pressure_noise_sigma(P)
    if not (np.all(np.isfinite(P)) and np.isfinite(sigma_P)):
        raise IdentificationError(
            "paper method: the pressure P = (F_T - k_r x)/A_p (Eq. 1) overflows; "
            "check the units of x [m] and F_T [N]"
        )

    states, sds = [], []
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        for i, (y, A, m, c0, k0) in enumerate(
            ((y1, p.A_1, p.m_1, p.c_1, p.k_1), (y2, p.A_2, p.m_2, p.c_2, p.k_2)), start=1
        ):
            s, sd = _run_orifice(
                i, y, A * P / m, m, T, c0, k0, A * sigma_P / m, rel_sigma0, meas_rel_noise,
                _typo, progress, done=0.5 * (i - 1), share=0.5,
            )
            states.append(s)
            sds.append(sd)

    slug_est = np.column_stack([states[0][:, :2], states[1][:, :2]])

    # k_p from Eqs. (2)-(3), least squares over the record after the filters' transient.
    start = int(SKIP_FRACTION * N)
    x_p = (p.A_1 * slug_est[:, 0] + p.A_2 * slug_est[:, 2]) / p.A_p
    r = (x_p - x)[start:]
    yk = -(P * p.A_p)[start:]
    rr = float(r @ r)
    if not (np.isfinite(rr) and rr > 0):
        raise IdentificationError(
            "paper method: x_p - x is zero over the record; k_p cannot be fitted (Eq. 3)"
        )
    k_p = float(r @ yk) / rr
    resid = yk - k_p * r
    dof = max(r.size - 1, 1)
    s_kp = math.sqrt(float(resid @ resid) / dof / rr)
    if not (np.isfinite(k_p) and k_p > 0):
        raise IdentificationError(
            f"paper method: least-squares k_p = {k_p:.4g} N/m from Eq. (3) is not positive"
        )

    params = {
        "c_1": float(states[0][-1, 2]),
        "k_1": float(states[0][-1, 3]),
        "c_2": float(states[1][-1, 2]),
        "k_2": float(states[1][-1, 3]),
        "k_p": k_p,
    }
    sigma = {
        "c_1": float(sds[0][-1, 2]),
        "k_1": float(sds[0][-1, 3]),
        "c_2": float(sds[1][-1, 2]),
        "k_2": float(sds[1][-1, 3]),
        "k_p": s_kp,
    }
    trace_values = {
        "c_1": states[0][:, 2].copy(),
        "k_1": states[0][:, 3].copy(),
        "c_2": states[1][:, 2].copy(),
        "k_2": states[1][:, 3].copy(),
        "k_p": np.full(N, k_p),
    }
    trace_sigma = {
        "c_1": sds[0][:, 2].copy(),
        "k_1": sds[0][:, 3].copy(),
        "c_2": sds[1][:, 2].copy(),
        "k_2": sds[1][:, 3].copy(),
        "k_p": np.full(N, s_kp),
    }
    notes = _notes(p, params, y1, y2, P, T, sigma_P, meas_rel_noise, start, _typo)
    if progress is not None:
        progress(1.0)
    return PaperEstimate(params, sigma, slug_est, trace_values, trace_sigma, notes)


def measure_euler_bias(
    y: np.ndarray, P: np.ndarray, A: float, m: float, T: float, start: int = 0
) -> dict[str, float]:
    """Euler's bias on ``(c_i, k_i)`` as seen on one record.

    Two least-squares fits of ``m x'' + c x' + k x = A P`` to the samples from ``start`` on:
    one with the differences the Euler map of Eq. (21) implies
    (``x'' -> (x_{k+2} - 2 x_{k+1} + x_k)/T^2``, ``x' -> (x_{k+1} - x_k)/T``, ``x, P`` at ``k``),
    one with second-order central differences (everything at one sample; error O(T^2)). Their
    difference is the bias the explicit Euler scheme puts on the parameters for this record's
    spectrum; the same noise enters both fits, so it largely cancels in the difference.

    Arguments:
        y: (T,) slug displacement [m].
        P: (T,) upper-chamber pressure [Pa].
        A, m: the orifice's area [m^2] and slug mass [kg]; T: sample interval [s].
        start: first sample used.

    Returns:
        ``c_euler, k_euler`` (Euler fit), ``c_central, k_central`` (central fit),
        ``dc = c_euler - c_central``, ``dk = k_euler - k_central`` [N s/m, N/m].
    """
    y = np.asarray(y, dtype=float)
    P = np.asarray(P, dtype=float)
    acc = (y[2:] - 2.0 * y[1:-1] + y[:-2]) / T**2
    s = slice(min(start, max(acc.size - 2, 0)), None)
    # Euler: x, x', P at k; x'' spans k .. k+2.
    M_e = np.column_stack([(y[1:-1] - y[:-2]) / T, y[:-2]])[s]
    b_e = (A * P[:-2] - m * acc)[s]
    # Central: everything at k+1.
    M_c = np.column_stack([(y[2:] - y[:-2]) / (2.0 * T), y[1:-1]])[s]
    b_c = (A * P[1:-1] - m * acc)[s]
    ce, ke = np.linalg.lstsq(M_e, b_e, rcond=None)[0]
    cc, kc = np.linalg.lstsq(M_c, b_c, rcond=None)[0]
    return {
        "c_euler": float(ce),
        "k_euler": float(ke),
        "c_central": float(cc),
        "k_central": float(kc),
        "dc": float(ce - cc),
        "dk": float(ke - kc),
    }


def _notes(p, params, y1, y2, P, T, sigma_P, meas_rel_noise, start, typo) -> list[str]:
    notes = [
        "paper method (Eqs. 10-21): needs the slug displacements x_1, x_2 as measurements, "
        "so it runs on virtual-rig records only; they are taken as measured with "
        f"{100 * meas_rel_noise:g} % noise",
        f"pressure noise from the record (second difference): sigma_P = {sigma_P:.3g} Pa, used "
        "as the slug-velocity process noise",
    ]
    if typo:
        notes.append("Eq. (21) run with the paper's printed (+) sign of the x_i term: wrong physics")
    parts = []
    for i, (y, A, m) in enumerate(((y1, p.A_1, p.m_1), (y2, p.A_2, p.m_2)), start=1):
        b = measure_euler_bias(y, P, A, m, T, start)
        parts.append(
            f"c_{i} {b['dc']:+.3g} N s/m ({100 * b['dc'] / b['c_central']:+.1f} %), "
            f"k_{i} {b['dk']:+.3g} N/m ({100 * b['dk'] / b['k_central']:+.1f} %)"
        )
    notes.append(
        "Euler discretisation (Eq. 21) biases c_i, k_i (about +m_i w^2 T, +c_i w^2 T/2); "
        "measured on this record, not corrected, not in their sigma: " + "; ".join(parts)
    )
    return notes
