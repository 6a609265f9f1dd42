"""Identify the unknown mount parameters ``c_1, c_2, k_1, k_2, k_p`` from a rig record.

Two methods (``docs/identification.md`` describes both):

``joint`` (default): only what a rig measures. Steps:

1. take the dynamic parts (means removed: the preload and the static deflection are the
   equilibrium the model is about);
2. estimate the sensor noise of ``x`` and ``F_T`` from the record itself (fourth differences,
   robust scale), and clean ``x`` of sensor noise outside its excited band (DFT bins below
   20x the noise floor are zeroed): noise on an input is not an excitation of the mount, and
   leaving it in would make unexcited frequencies look informative;
3. run the joint EKF (:mod:`.ekf`): a short burn-in with the parameters held, so the slug
   states settle, then slug states and log-parameters together;
4. refine by Gauss-Newton on the output error (:mod:`.output_error`), which removes the
   EKF's linearisation bias (large on sweeps), with the EKF's initial covariance as prior;
5. report 1-sigma from the curvature (Fisher information + prior), and judge
   identifiability from the data's own Fisher information: a parameter whose 1-sigma stays
   above 10 % is listed as not determined by the record.

``paper``: the paper's per-orifice EKFs (:mod:`.paper`), which need the slug displacements
``x_1, x_2`` that only a virtual-rig record carries.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from ..errors import RecordError
from ..model import LinearMount
from ..params import MountParams
from ..records import Record
from .ekf import N_SLUG, N_STATE, PARAM_NAMES, JointEKF, JointModel
from .output_error import fit_output_error, simulate_output
from .result import IdentificationError, IdentificationResult, ParameterTrace

__all__ = [
    "METHODS",
    "MIN_SAMPLES",
    "identify",
    "identify_joint",
    "identify_paper",
    "noise_sigma",
    "clean_input",
    "JointSettings",
]

METHODS = ("joint", "paper")
#: Implementations of the joint EKF (same filter): compiled, and the reference on filterpy
#: (:class:`.reference.FilterpyJointEKF`, for checks and the speed benchmark).
FILTERS = ("fast", "filterpy")
#: Fewest samples a record must have: the burn-in plus enough to estimate five parameters.
MIN_SAMPLES = 500
#: A fit error (RMS residual over RMS F_T) above this means the model does not describe
#: the record at all; no result is written.
MAX_FIT_ERROR = 0.9
#: A parameter whose relative 1-sigma exceeds this is "not determined by the record".
UNDETERMINED_REL_SIGMA = 0.10

Progress = Callable[[str], None]


class JointSettings:
    """Tuning of the joint method (class attributes; the defaults are what the tests check).

    ================  =====  ========================================================
    name              unit   meaning
    ================  =====  ========================================================
    prior_sigma       log    1-sigma of the initial guess of each parameter (0.5: a
                             factor 1.65 either way)
    burn_in           s      parameters held while the slug states settle (capped at
                             10 % of the record)
    clean_gamma       1      DFT bins of x below this multiple of the noise floor are
                             zeroed
    runaway           log    an estimate further than this from the guess is a fault
                             (ln 100: a factor 100)
    ekf_R_factor      1      the EKF runs with this multiple of the estimated noise
                             variance: a cautious gain while the parameters may still
                             be 40 % off keeps it from running away (with 1 it ran away
                             on 3 of 4 multisine records started 40 % off); its
                             estimate only starts the refinement, which weights the
                             data with the real noise
    ================  =====  ========================================================
    """

    prior_sigma = 0.5
    burn_in = 0.1
    clean_gamma = 20.0
    runaway = math.log(100.0)
    ekf_R_factor = 10.0


def noise_sigma(signal: np.ndarray) -> float:
    """White-noise standard deviation of a sampled signal, from its fourth differences.

    A smooth signal nearly vanishes under the fourth difference while white noise of
    variance s^2 gives variance 70 s^2; the median absolute deviation makes the estimate
    robust to the few samples where the signal does not vanish.
    """
    d = np.diff(np.asarray(signal, dtype=float), 4)
    if d.size == 0:
        return 0.0
    mad = np.median(np.abs(d - np.median(d)))
    return float(1.4826 * mad / math.sqrt(70.0))


def clean_input(
    x: np.ndarray, sigma: float, gamma: float = JointSettings.clean_gamma
) -> tuple[np.ndarray, np.ndarray]:
    """Zero the DFT bins of ``x`` whose power is below ``gamma`` times the noise floor.

    Returns ``(x_clean, kept)``: the cleaned signal and the boolean mask of kept bins
    (``numpy.fft.rfftfreq`` order). With ``sigma = 0`` nothing is removed.
    """
    X = np.fft.rfft(x)
    kept = np.abs(X) ** 2 > gamma * x.size * sigma**2
    kept[0] = False  # the mean is not dynamics
    return np.fft.irfft(X * kept, n=x.size), kept


def _dynamic_parts(record: Record) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    t = record["t"] - record["t"][0]
    x = record["x"] - record["x"].mean()
    y = record["F_T"] - record["F_T"].mean()
    return t, x, y


def _check_record(record: Record, known: MountParams) -> None:
    if len(record) < MIN_SAMPLES:
        raise RecordError(
            f"{record.name}: {len(record)} samples, expected at least {MIN_SAMPLES} for the filter"
        )
    if "u" in record and np.any(record["u"] != 0.0):
        row = int(np.argmax(record["u"] != 0.0)) + 1
        raise RecordError(
            f"{record.name}: row {row}, column 'u': the valve moved; identification needs a "
            "passive record (valve at rest, u = 0)"
        )
    # RK4 and the exact discretisation need the fastest mode well resolved.
    w_max = float(np.max(np.abs(np.linalg.eigvals(LinearMount.from_params(known).A))))
    if record.dt * w_max > 0.5:
        raise RecordError(
            f"{record.name}: sample rate {record.rate:g} Hz is too low for this mount (fastest "
            f"mode {w_max / (2 * math.pi):.4g} Hz); expected at least {2 * w_max:.4g} Hz"
        )


def identify(
    record: Record, initial: MountParams, method: str = "joint", progress: Progress | None = None
) -> IdentificationResult:
    """Identify ``c_1, c_2, k_1, k_2, k_p`` from a record.

    Arguments:
        record: a validated rig record (``t, x, F_T``; ``x_1, x_2`` for ``method="paper"``).
        initial: known parameters and the initial guesses of the unknowns.
        method: ``"joint"`` or ``"paper"``.
        progress: called with a short line at each stage (the first once the record is accepted).

    Raises:
        RecordError: the record cannot be used (too short, valve moving, too slow a rate,
            missing columns for the method).
        IdentificationError: the estimator diverged or ran away, or its arithmetic overflowed.
    """
    if method not in METHODS:
        raise ValueError(f"method: got {method!r}, expected one of: {', '.join(METHODS)}")
    # The numeric core stops at its first overflow or invalid operation (inf - inf, 0 / 0),
    # in one line, rather than print RuntimeWarnings and go on with inf and nan. An underflow
    # to zero is ordinary (decaying exponentials) and goes on.
    try:
        with np.errstate(over="raise", invalid="raise", divide="raise", under="ignore"):
            _check_record(record, initial)
            if method == "paper":
                _check_paper_columns(record)
            if progress is not None:  # after the checks: a refused record is one line, no progress before it
                progress(f"{record.name}: {len(record)} samples at {record.rate:g} Hz, method {method}")
            if method == "joint":
                return identify_joint(record, initial, progress)
            return identify_paper(record, initial, progress)
    except (FloatingPointError, OverflowError, ZeroDivisionError) as exc:
        raise IdentificationError(
            f"{record.name}: the {method} identification cannot compute with this record and these known "
            f"parameters ({_arithmetic(exc)}); expected signals and parameters of physical size"
        ) from None


def _arithmetic(exc: ArithmeticError) -> str:
    """What went wrong in the numbers, in a few words."""
    if isinstance(exc, FloatingPointError):
        return str(exc)  # numpy's "overflow encountered in multiply"
    if isinstance(exc, ZeroDivisionError):
        return "a division by zero"
    return "a number beyond the float range"


def identify_joint(
    record: Record,
    initial: MountParams,
    progress: Progress | None = None,
    filter_impl: str = "fast",
) -> IdentificationResult:
    """The joint method; see the module docstring.

    ``filter_impl``: ``"fast"`` (compiled, the default) or ``"filterpy"`` (the reference
    implementation of the same filter, for checks and the speed benchmark).
    """
    say = progress or (lambda msg: None)
    S = JointSettings
    t, x_raw, y = _dynamic_parts(record)
    dt = record.dt
    sx, sy = noise_sigma(x_raw), noise_sigma(y)
    x, kept = clean_input(x_raw, sx)
    freqs = np.fft.rfftfreq(x.size, dt)[kept]
    if freqs.size == 0:
        raise RecordError(f"{record.name}: column 'x' has no content above its noise; nothing to fit")
    k_total = initial.k_r + initial.k_p
    kept_fraction = kept.sum() / kept.size
    R0 = max(sy**2 + (k_total * sx) ** 2 * kept_fraction, 1e-12 * float(np.var(y)))
    say(
        f"noise: x {sx:.3g} m, F_T {sy:.3g} N; excited band {freqs.min():.1f}-{freqs.max():.1f} Hz "
        f"({freqs.size} bins)"
    )

    model = JointModel.of(initial)
    ekf_theta, hist_xi, hist_sd = _run_joint_ekf(
        model, dt, x, y, R0, record.name, say, filter_impl, sx * math.sqrt(kept_fraction)
    )

    say("output-error refinement (Gauss-Newton)")
    start = ekf_theta
    fit = fit_output_error(x, y, dt, model, start, R0, S.prior_sigma)
    fit0 = fit_output_error(x, y, dt, model, np.zeros(5), R0, S.prior_sigma) if _far(ekf_theta) else None
    if fit0 is not None and _cost(fit0, S) < _cost(fit, S):
        fit = fit0
    if not (np.all(np.isfinite(fit.theta)) and np.all(np.isfinite(fit.cov_theta))):
        raise IdentificationError(f"{record.name}: the output-error refinement did not converge")

    mount = model.mount(fit.theta)
    sd_theta = np.sqrt(np.maximum(np.diag(fit.cov_theta), 0.0))
    est = model.params(fit.theta)
    sigma = {n: est[n] * float(sd_theta[i]) for i, n in enumerate(PARAM_NAMES)}
    undetermined = [n for i, n in enumerate(PARAM_NAMES) if sd_theta[i] > UNDETERMINED_REL_SIGMA]
    ident = _identifiability(fit, freqs, S.prior_sigma)
    ekf_params = model.params(ekf_theta)
    ekf_sd = hist_sd[-1, 4:]
    notes = []
    if undetermined:
        notes.append(
            f"not determined by this record: {', '.join(undetermined)} (1-sigma above "
            f"{UNDETERMINED_REL_SIGMA:.0%}; the data inform {ident['rank']} of 5 directions)"
        )
    z_ekf = np.abs(ekf_theta - fit.theta) / np.maximum(ekf_sd, 1e-12)
    if np.any(z_ekf > 3.0):
        worst = PARAM_NAMES[int(np.argmax(z_ekf))]
        notes.append(
            f"the EKF alone ended {z_ekf.max():.0f} of its own sigmas from the refined estimate "
            f"(worst: {worst}); its covariance is not an identifiability test"
        )
    fit_error = float(np.sqrt(np.mean(fit.residual**2)) / np.sqrt(np.mean(y**2)))
    if fit_error > MAX_FIT_ERROR:
        raise IdentificationError(
            f"{record.name}: the identified model explains only {1 - fit_error:.0%} of the "
            f"dynamic F_T (fit error {fit_error:.0%}); the record does not fit this mount "
            "model (check units, columns and the known parameters)"
        )
    # The EKF's states are the filter's estimate of the slugs (paper Figs. 5-6).
    slug_est = hist_xi[:, :4].copy()
    values = model.values(hist_xi[:, N_SLUG:])  # (T, 5)
    trace = ParameterTrace(
        t=t,
        values={n: values[:, i] for i, n in enumerate(PARAM_NAMES)},
        sigma={n: values[:, i] * hist_sd[:, N_SLUG + i] for i, n in enumerate(PARAM_NAMES)},
    )
    F_model = fit.model_F_T
    return IdentificationResult(
        method="joint",
        record=record.name,
        mount=mount,
        initial=initial,
        sigma=sigma,
        fit_error=fit_error,
        undetermined=undetermined,
        identifiability=ident
        | {
            "ekf_estimate": {n: float(v) for n, v in ekf_params.items()},
            "ekf_sigma": {n: float(ekf_params[n] * ekf_sd[i]) for i, n in enumerate(PARAM_NAMES)},
            "noise_sigma_x": sx,
            "noise_sigma_F_T": sy,
            "refinement_iterations": int(fit.iterations),
            "force_offset": float(fit.offset),
        },
        t=t,
        x=x,
        F_T=y,
        F_T_model=F_model,
        slug_est=slug_est,
        slug_true=_slug_truth(record),
        trace=trace,
        notes=notes,
    )


def _check_paper_columns(record: Record) -> None:
    """The paper's method needs the slug displacements: refuse a record without them."""
    missing = [c for c in ("x_1", "x_2") if c not in record]
    if missing:
        raise RecordError(
            f"{record.name}: missing column {missing[0]!r}; the paper's method measures the slug "
            "displacements x_1, x_2, which only a virtual-rig record carries (use --method joint)"
        )


def identify_paper(
    record: Record, initial: MountParams, progress: Progress | None = None
) -> IdentificationResult:
    """The paper's method (Eqs. 10-21, one EKF per orifice, then k_p by least squares)."""
    from .paper import run_paper_method

    say = progress or (lambda msg: None)
    _check_paper_columns(record)
    t, x, y = _dynamic_parts(record)
    x_1, x_2 = _slug_truth(record).T
    say(f"paper's method: two per-orifice EKFs over {t.size} samples (filterpy)")
    last = [-1.0]

    def tick(fraction: float) -> None:
        if fraction - last[0] >= 0.25:
            last[0] = fraction
            say(f"  {fraction:4.0%}")

    try:
        est = run_paper_method(x, y, x_1, x_2, record.dt, initial, progress=tick)
    except IdentificationError as exc:  # its message names the filter and the sample; here, the record too
        raise IdentificationError(f"{record.name}: {exc}") from None
    mount = initial.replace(**est.params)
    F_model, _ = simulate_output(mount, record.dt, x)
    skip = t.size // 10  # the simulation starts at rest; judge the fit past its transient
    fit_error = float(np.sqrt(np.mean((y - F_model)[skip:] ** 2)) / np.sqrt(np.mean(y[skip:] ** 2)))
    undetermined = [n for n in PARAM_NAMES if est.sigma[n] > UNDETERMINED_REL_SIGMA * est.params[n]]
    notes = list(est.notes)
    if undetermined:
        notes.append(f"not determined by this record: {', '.join(undetermined)} (1-sigma above 10 %)")
    return IdentificationResult(
        method="paper",
        record=record.name,
        mount=mount,
        initial=initial,
        sigma={n: float(est.sigma[n]) for n in PARAM_NAMES},
        fit_error=fit_error,
        undetermined=undetermined,
        identifiability={},
        t=t,
        x=x,
        F_T=y,
        F_T_model=F_model,
        slug_est=est.slug_est,
        slug_true=_slug_truth(record),
        trace=ParameterTrace(t=t, values=est.trace_values, sigma=est.trace_sigma),
        notes=notes,
    )


def _slug_truth(record: Record) -> np.ndarray | None:
    """(T, 2) the record's simulated slug displacements (means removed), if it has them."""
    if "x_1" not in record or "x_2" not in record:
        return None
    return np.column_stack([record["x_1"] - record["x_1"].mean(), record["x_2"] - record["x_2"].mean()])


def _far(theta: np.ndarray) -> bool:
    """The EKF moved more than the prior allows: also try the refinement from the guess."""
    return bool(np.max(np.abs(theta)) > 2.0 * JointSettings.prior_sigma)


def _cost(fit, S) -> float:
    return float(fit.residual @ fit.residual / fit.R + np.sum(fit.theta**2) / S.prior_sigma**2)


def _run_joint_ekf(model, dt, x, y, R, name, say, filter_impl="fast", sigma_x_band=0.0):
    """Burn-in with the parameters held, then the joint EKF over the rest of the record."""
    if filter_impl not in FILTERS:
        raise ValueError(f"filter_impl: got {filter_impl!r}, expected one of: {', '.join(FILTERS)}")
    S = JointSettings
    T = x.size
    n_burn = int(min(max(S.burn_in / dt, 10), 0.1 * T))
    states_sd = _state_scale(x, dt)
    P0 = np.zeros((N_STATE, N_STATE))
    P0[:4, :4] = np.diag(states_sd**2)
    P0[4:, 4:] = np.eye(5) * 1e-14  # parameters held
    Q = _process_noise(model, dt, sigma_x_band, states_sd)
    if filter_impl == "fast":
        make_filter = JointEKF
    else:
        from .reference import FilterpyJointEKF as make_filter
    ekf = make_filter(model, dt, np.zeros(N_STATE), P0, Q, R * S.ekf_R_factor)
    say(f"joint EKF: {T} samples (burn-in {n_burn})")
    h1 = ekf.run(x[:n_burn], y[:n_burn])
    _check_run(h1, 0, dt, name)
    # Release the parameters. The slug states restart with an uncertainty of the size of
    # their own motion in the burn-in: a filter certain of its states would blame every
    # innovation on the parameters, and one far too uncertain lets them run.
    P = np.zeros((N_STATE, N_STATE))
    P[:4, :4] = np.diag(np.maximum(np.var(h1.xi[:, :4], axis=0), 1e-30))
    P[4:, 4:] = np.eye(5) * S.prior_sigma**2
    ekf.set_covariance(P)
    h2 = ekf.run(x[n_burn - 1 :], y[n_burn - 1 :])
    _check_run(h2, n_burn - 1, dt, name)
    hist_xi = np.vstack([h1.xi, h2.xi[1:]])
    hist_sd = np.vstack([h1.sd, h2.sd[1:]])
    theta = ekf.xi[4:].copy()
    runaway = np.nonzero(np.any(np.abs(hist_xi[:, 4:]) > S.runaway, axis=1))[0]
    if runaway.size:
        k = int(runaway[0])
        j = int(np.argmax(np.abs(hist_xi[k, 4:])))
        raise IdentificationError(
            f"{name}: the joint EKF ran away at sample {k} (t = {k * dt:.4f} s): "
            f"{PARAM_NAMES[j]} left the range guess/100 ... guess*100"
        )
    if not _positive_definite(ekf.P):
        raise IdentificationError(
            f"{name}: the joint EKF's covariance is not positive definite at the end"
        )
    return theta, hist_xi, hist_sd


def _process_noise(model: JointModel, dt: float, sigma_x: float, states_sd: np.ndarray) -> np.ndarray:
    """Process noise of the slug velocities: the sensor noise left on the input ``x``.

    Noise ``sigma_x`` on ``x`` reaches the slug accelerations through ``A_i k_p / (A_p m_i)``;
    over a step that is a velocity noise of that times ``sigma_x dt``. A floor of 1e-6 of
    the states' scale keeps the covariance from collapsing to singular (without any process
    noise it does, and rounding then makes it indefinite on long sweeps).
    """
    c = model.consts
    Q = np.zeros((N_STATE, N_STATE))
    for i, (A, m) in ((1, (c.A_1, c.m_1)), (3, (c.A_2, c.m_2))):
        Q[i, i] = max((A * c.k_p / (c.A_p * m) * sigma_x * dt) ** 2, (1e-6 * states_sd[i]) ** 2)
    return Q


def _positive_definite(P: np.ndarray) -> bool:
    """Positive definite up to rounding, judged on the correlation matrix (the entries of
    ``P`` span many decades, which defeats a plain Cholesky test)."""
    d = np.diag(P)
    if not (np.all(np.isfinite(P)) and np.all(d > 0)):
        return False
    C = P / np.sqrt(np.outer(d, d))
    return bool(np.linalg.eigvalsh(0.5 * (C + C.T)).min() > -1e-9)


def _check_run(h, offset, dt, name) -> None:
    if h.n_ok < h.xi.shape[0]:
        k = offset + h.n_ok - 1
        raise IdentificationError(
            f"{name}: the joint EKF diverged at sample {k} (t = {k * dt:.4f} s): "
            "non-finite state or covariance"
        )


def _state_scale(x: np.ndarray, dt: float) -> np.ndarray:
    """Generous standard deviations of the slug states, for the filter's initial covariance.

    Slugs move up to an order of magnitude more than the engine side (their area is small
    against the piston's), at the record's dominant frequency.
    """
    X = np.abs(np.fft.rfft(x))
    f_dom = max(float(np.fft.rfftfreq(x.size, dt)[np.argmax(X)]), 1.0)  # Hz
    pos = max(20.0 * float(np.std(x)), 1e-9)
    vel = 2 * math.pi * f_dom * pos
    return np.array([pos, vel, pos, vel])


def _identifiability(fit, freqs: np.ndarray, prior_sigma: float) -> dict:
    """Figures of the data's Fisher information on the log-parameters (z0 marginalised)."""
    F = fit.fisher_theta
    w, V = np.linalg.eigh(F)
    w = np.clip(w, 0.0, None)
    # A direction is informed when the data's information beats the prior's 1/s0^2.
    informed = w > 1.0 / prior_sigma**2
    return {
        "rank": int(informed.sum()),
        "fisher_eigenvalues": [float(v) for v in w[::-1]],
        "condition_number": float(w.max() / w.min()) if w.min() > 0 else float("inf"),
        "prior_sigma_log": float(prior_sigma),
        "excited_band_hz": [float(freqs.min()), float(freqs.max())],
        "excited_bins": int(freqs.size),
        "least_informed_direction": {
            n: float(V[i, 0]) for i, n in enumerate(PARAM_NAMES)
        },
    }
