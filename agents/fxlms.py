"""FxLMS: adaptive feedforward on the engine-order references, with the secondary path
re-estimated online.

The valve command is ``u = u0 + sum_k w_s,k sin(k phase) + w_c,k cos(k phase)`` (k = 1: the
2nd engine order, k = 2: the 4th) with the 2nd-order engine phase from the crank signal
(observation rows ``OBS_SIN2``, ``OBS_COS2``, half a control step ahead, since the
command is held over the step). In complex amplitudes (``W_k = w_s,k + j w_c,k``, the
convention of :func:`agents.signals.order_amplitude`, in which a linear path multiplies
amplitudes) the error's order-``k`` amplitude is ``E_k = P_k + S_k W_k``: the passive
force's plus the secondary path's response to the command. The weights follow the
filtered-x LMS rule

    W_k <- W_k - mu_k e conj(S^_k) z_k,   z_k = sin(k phase) + j cos(k phase),   mu_k = mu0 / |S^_k|^2

with ``e`` the measured dynamic transmitted force (observation row 5 times ``F_ref``), which
on average is ``W_k <- W_k - (mu0 / 2) E_k / S^_k``: a Newton step, converging in about
``2 / mu0`` control steps (``mu0 = 0.02``: 0.1 s at 1 kHz) when ``S^_k = S_k``. With a phase
error ``phi`` between ``S^_k`` and the plant's ``S_k`` the step turns by ``phi``; beyond 90
degrees it climbs the error instead of descending it, which is how the offline FxLMS
diverges on a plant it was not designed on.

So ``S^_k = S_k,model(f2) G_k``: the path measured offline on the model (the identified
mount, actuator linearised about ``u0``, :mod:`agents.secondary_path`, interpolated over a grid
of frequencies) times a complex correction ``G_k`` (start 1) re-estimated online from the
response to the controller's own weight changes. Over each 2nd-order period the controller
fits the error's order amplitudes ``E_k`` (least squares with a mean and a trend: no leakage
between the orders) and takes one recursive least-squares step (forgetting ``forget`` per
period) of the per-order regression

    E_k = P_k + G_k X_k,   X_k = S_k,model(f2) * (mean weight W_k over the period)

jointly in the disturbance ``P_k`` and ``G_k``. Levels, not increments: the weights' swing
from 0 to the cancelling value (or, on a plant with the phase wrong, away from it) is as large
as the disturbance itself, which is what makes ``G`` stand out of the start transient and the
noise. The prior ``G_k = 1`` weighs ``prior`` [N^2] in the least squares: a weight swing must
move the force by more than about ``sqrt(prior)`` (10 N, the passive 2nd order's size) before
the data outweigh the model, so on a plant the model fits ``G`` stays near 1 (within about 15 %, 10 degrees) and the
offline FxLMS barely changes, while on one whose path is turned by more than 90 degrees the growing force
identifies the turn within a few periods and the weights turn back. Nothing is injected.
``|G|`` is kept within [1/10, 10], the weights within the valve's range (``u`` in [0, 1]).
``online=False`` is the offline FxLMS (``G = 1``).

Error filtering (standard practice when the error carries a broadband disturbance the
controller cannot cancel): ``e`` is first high-passed (Butterworth, ``hp_order`` 4, at
``hp_cutoff`` 18 Hz, below the lowest 2nd order of the scenarios, 20 Hz, above the road input's
15 Hz band), and the filter's complex response ``H(k f2)`` at each order is folded into the path
the update divides by (``S^_k = S_k,model G_k H(k f2)``), so the filtered-x step stays a
Newton step. Why: LMS misadjustment grows with the error power, and on ``road`` the raw force is
6 times the orders' (49 N against 8 N RMS): the weights jittered by as much as their cancelling
value and the path estimate ran to ``|G| = 0.1``. The path estimator fits the filtered error,
and as ``X_k`` the same fit of the model's response to each order's weights filtered by the same
high-pass (not the mean weight times ``S H``: during the start the filter's lag would read as a
smaller path). ``hp_cutoff=None``: the raw error. A larger step (``mu0 = 0.04``) or one boosted
while the error rises gained 1-2 dB on ``idle-load`` and lost 3-10 dB on ``runup``: not used.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from scipy.signal import butter

from .base import Controller, design_items, engine_order, measured_force, u_to_action
from .secondary_path import secondary_path

__all__ = ["FxLMSController"]

#: the range of |G|: the plant's path within a factor 10 of the model's
G_RANGE = (0.1, 10.0)


class FxLMSController(Controller):
    """Adaptive feedforward on the engine orders (see the module docstring).

    Arguments:
        mu0: normalised step size of the weights (per control step).
        u0: mean valve command the actuator is linearised about.
        f_grid: engine (2nd-order) frequencies [Hz] at which ``S`` is estimated.
        orders: harmonics of the 2nd-order phase to cancel (1: the 2nd engine order,
            2: the 4th), each with its own two weights and secondary path.
        online: re-estimate the secondary path online (False: the offline model's alone).
        forget: forgetting factor of the path's least squares, per period.
        prior: weight of the model's path in that least squares [N^2]: the force change a
            weight change must make to move ``G`` as much as the prior holds it.
        hp_cutoff: corner [Hz] of the error's high-pass (None: adapt on the raw error).
        hp_order: order of that Butterworth high-pass.
    """

    name = "fxlms"

    def __init__(
        self, mu0: float = 0.02, u0: float = 0.5, f_grid: Sequence[float] = (18.0, 22.0, 25.0, 28.0, 32.0),
        orders: Sequence[int] = (1, 2), online: bool = True, forget: float = 0.99, prior: float = 100.0,
        hp_cutoff: float | None = 18.0, hp_order: int = 4,
    ) -> None:
        self.mu0, self.u0 = mu0, u0
        self.hp_cutoff, self.hp_order = hp_cutoff, hp_order
        self.f_grid = np.asarray(f_grid, dtype=float)
        self.orders = tuple(orders)
        self.online, self.forget, self.prior = online, forget, prior
        self._S = None

    def reset(self, env: Any, info: dict[str, Any]) -> None:
        if self._S is None:
            kw = dict(design_items(env))
            self._S = np.array(
                [[secondary_path(float(f), self.u0, order=k, **kw) for f in self.f_grid] for k in self.orders]
            )
        self.dt = 1.0 / env.control_rate
        n = len(self.orders)
        self.W = np.zeros(n, dtype=complex)  # the weights, w_s + j w_c
        self.G = np.ones(n, dtype=complex)  # the online correction of the model's path
        # least squares of E_k = P_k + G_k X_k per order: estimates [P, G] and their covariance
        self._theta = np.array([[0.0, 1.0]] * n, dtype=complex)
        self._cov = np.array([np.diag([1e6, 1.0 / self.prior])] * n, dtype=complex)
        self._win = {"e": [], "z": [], "X": []}  # the current period's samples
        self._ph_prev = None
        if self.hp_cutoff is None:
            self._sos = np.zeros((0, 6))
        else:
            self._sos = butter(self.hp_order, self.hp_cutoff, "highpass", fs=env.control_rate, output="sos")
        self._zi = np.zeros((1 + n, len(self._sos), 2))  # the filters' states: the error's, each y's

    def _hp(self, e: float, zi: np.ndarray) -> float:
        """One sample of the error high-pass (direct form II transposed biquads, state ``zi``)."""
        for i, (b0, b1, b2, _, a1, a2) in enumerate(self._sos):
            y = b0 * e + zi[i, 0]
            zi[i, 0] = b1 * e - a1 * y + zi[i, 1]
            zi[i, 1] = b2 * e - a2 * y
            e = y
        return e

    def _H_at(self, f: np.ndarray) -> np.ndarray:
        """The error high-pass's complex response at frequencies ``f`` [Hz]."""
        zm = np.exp(-2j * np.pi * np.asarray(f) * self.dt)
        H = np.ones_like(zm)
        for b0, b1, b2, _, a1, a2 in self._sos:
            H = H * (b0 + b1 * zm + b2 * zm**2) / (1.0 + a1 * zm + a2 * zm**2)
        return H

    @property
    def w(self) -> np.ndarray:
        """The weights as ``[[w_s, w_c], ...]``, one row per order."""
        return np.column_stack([self.W.real, self.W.imag])

    def _S_at(self, f2: float) -> np.ndarray:
        re = [np.interp(f2, self.f_grid, S.real) for S in self._S]
        im = [np.interp(f2, self.f_grid, S.imag) for S in self._S]
        return np.array(re) + 1j * np.array(im)

    def _identify(self, e: float, z: np.ndarray, y: np.ndarray, f2: float) -> None:
        """Collect a period of the (filtered) error ``e`` and of the (filtered) model responses
        ``y`` to each order's weights; at its end, fit both's order amplitudes (with a mean and
        a trend: ``E_k`` of the error, ``X_k`` of order ``k``'s response) and take one recursive
        least-squares step of ``E_k = P_k + G_k X_k``."""
        win = self._win
        win["e"].append(e), win["z"].append(z), win["X"].append(y)
        N = max(int(round(1.0 / (f2 * self.dt))), 4)
        if len(win["e"]) < N:
            return
        ev, zv, yv = np.array(win["e"]), np.array(win["z"]), np.array(win["X"])
        for v in win.values():
            v.clear()
        n, no = len(ev), zv.shape[1]
        A = np.column_stack([np.ones(n), np.linspace(-1.0, 1.0, n), zv.real, zv.imag])
        c, *_ = np.linalg.lstsq(A, np.column_stack([ev, yv]), rcond=None)
        amp = c[2:2 + no] + 1j * c[2 + no:]  # (orders, 1 + orders): the amplitudes of e and of each y
        E = amp[:, 0]
        X = np.diag(amp[:, 1:])
        for i in range(no):
            phi = np.array([1.0, X[i]])
            Pc = self._cov[i]
            K = Pc @ phi.conj() / (self.forget + phi @ Pc @ phi.conj())
            self._theta[i] += K * (E[i] - phi @ self._theta[i])
            self._cov[i] = (Pc - np.outer(K, phi @ Pc)) / self.forget
        G = self._theta[:, 1]
        self.G = np.clip(np.abs(G), *G_RANGE) * np.exp(1j * np.angle(G))

    def act(self, obs: np.ndarray, info: dict[str, Any]) -> np.ndarray:
        lead, f2 = (float(v) for v in engine_order(obs, self.dt))
        ph = lead - np.pi * f2 * self.dt  # the phase now, at the step's start
        k = np.array(self.orders)
        S_m = self._S_at(f2) * self._H_at(k * f2)  # the path as the filtered error sees it
        if self._ph_prev is not None:
            # Adapt on the error just measured, against the references that produced it.
            z = np.sin(k * self._ph_prev) + 1j * np.cos(k * self._ph_prev)
            e = self._hp(measured_force(obs, info), self._zi[0])
            if self.online:
                y = np.real(self._S_at(f2) * self.W * np.conj(z))  # the model's response to each order's weights
                yf = np.array([self._hp(float(v), self._zi[1 + i]) for i, v in enumerate(y)])
                self._identify(e, z, yf, f2)
            self.W -= self.mu0 * e * z / (S_m * self.G)
            limit = min(self.u0, 1.0 - self.u0)
            total = float(np.abs(self.W).sum())
            if total > limit:  # keep u within [0, 1]
                self.W *= limit / total
        self._ph_prev = ph
        u = self.u0 + float(np.sum(self.W.real * np.sin(k * lead) + self.W.imag * np.cos(k * lead)))
        return u_to_action(u)
