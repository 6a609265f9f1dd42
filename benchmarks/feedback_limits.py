"""Why linear feedback is limited on this mount: the secondary path's frequency response and
the sensitivity of the tuned PID and resonant loops, on the identified model.

The secondary path ``S(f)`` (force per unit of valve command at ``f``, the actuator
linearised about u = 0.5, :func:`agents.secondary_path.secondary_path` with the 2nd order at
``f``) is measured on a grid from 4 to 500 Hz (the control rate's Nyquist frequency). The
controllers act on samples of the force taken at the step boundaries and hold their command
over the step; ``S`` is referred to the middle of the step, so the loop from the sampled
force to itself is ``P(f) = S(f) exp(-j pi f dt)`` times the controller's own discrete
transfer function ``C(exp(j 2 pi f dt))``:

- PID (``e = -F``, the integrator updated after the command, backward-difference derivative):
  ``L = P (Kp + Ki dt z^-1 / (1 - z^-1) + Kd (1 - z^-1) / dt)``;
- resonant (``e = +F``, :mod:`agents.resonant` at a fixed 2nd-order frequency ``f2``):
  ``L = -P C_res``, ``C_res = -mu sum_k [c_k / (1 - exp(j w_k dt) z^-1) + conj]``,
  ``c_k = exp(j w_k dt / 2) / S(k f2)``.

The sensitivity ``1 / (1 + L)`` is the factor feedback applies to the force at each
frequency (below 1: reduced). The discrete-time Bode integral says that for a stable loop
with a stable, strictly proper ``L`` (the held command reaches the next sample, never the
same one) the mean of ``ln |1 / (1 + L)|`` over 0 to Nyquist is zero: every dB taken off
at the engine orders is put back elsewhere. The script prints ``S``, the loops and their
sensitivities at chosen frequencies, the sensitivity peaks and the Bode mean, checks the
predicted 2nd- and 4th-order reductions against episodes, scans the resonant gain ``mu``,
and draws ``docs/figures/feedback_limits.png``.

    python benchmarks/feedback_limits.py            # about 100 s on one (shared) core
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from agents.base import Controller
from agents.passive import PassiveController
from agents.pid import PIDController, tune_pid
from agents.resonant import ResonantController
from agents.rollout import run_episode
from agents.secondary_path import fixed_rpm_scenario, secondary_path
from agents.signals import order_db

DT = 1e-3  # the default control step, s
F2 = 25.0  # idle, Hz
GRID = np.unique(np.concatenate([np.arange(4.25, 70.0, 0.5), np.arange(70.0, 200.0, 5.0),
                                 np.arange(200.0, 501.0, 20.0)]))
SHOW = (5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 40.0, 45.0, 50.0, 60.0, 80.0, 100.0, 200.0)
FIGURE = Path(__file__).resolve().parents[1] / "docs" / "figures" / "feedback_limits.png"


def measure_S(freqs: np.ndarray) -> np.ndarray:
    """``S(f)`` on the identified model at each frequency (base scenario: the run-up's
    fixed-speed variant, as benchmarks/actuator_authority.py)."""
    return np.array([secondary_path(float(f), base="runup") for f in freqs])


def pid_loop(f: np.ndarray, S: np.ndarray, gains: tuple[float, float, float]) -> np.ndarray:
    kp, ki, kd = gains
    zi = np.exp(-2j * np.pi * f * DT)  # z^-1
    C = kp + ki * DT * zi / (1 - zi) + kd * (1 - zi) / DT
    return S * np.exp(-1j * np.pi * f * DT) * C


def resonant_loop(f: np.ndarray, S: np.ndarray, S_orders: dict[int, complex], mu: float,
                  f2: float = F2) -> np.ndarray:
    zi = np.exp(-2j * np.pi * f * DT)
    C = np.zeros_like(f, dtype=complex)
    for k, Sk in S_orders.items():
        wk = 2 * np.pi * k * f2
        c = np.exp(1j * wk * DT / 2) / Sk
        C += -mu * (c / (1 - np.exp(1j * wk * DT) * zi) + np.conj(c) / (1 - np.exp(-1j * wk * DT) * zi))
    return -S * np.exp(-1j * np.pi * f * DT) * C


def bode_mean(f: np.ndarray, L: np.ndarray) -> float:
    """Mean of ln|1/(1+L)| over 0..Nyquist (trapezoid on the grid; the resonant loop's
    notches are integrable), in dB: zero for a stable loop, by the Bode integral."""
    y = -np.log(np.abs(1 + L))
    return float(20 / np.log(10) * np.trapezoid(y, f) / (f[-1] - f[0]))


def sens_db(L: np.ndarray) -> np.ndarray:
    return -20 * np.log10(np.abs(1 + L))


def simulated_orders(ctrl: Controller, seed: int = 0) -> tuple[float, float]:
    """2nd- and 4th-order reductions [dB] of ``ctrl`` at idle held at 750 rpm (no drift)."""
    sc = fixed_rpm_scenario("idle", 30.0 * F2)
    p = run_episode(PassiveController(), seed=seed, scenario=sc)
    e = run_episode(ctrl, seed=seed, scenario=sc)
    h = p.F_T.size // 2
    return tuple(order_db(p.F_T[h:], p.phase[h:], e.F_T[h:], e.phase[h:], k) for k in (1, 2))


def main(figure: bool = True) -> None:
    """Print the tables and draw the figure (see the module docstring)."""
    S = measure_S(GRID)
    gains = tune_pid()
    S_orders = {1: secondary_path(F2, 0.5, order=1), 2: secondary_path(F2, 0.5, order=2)}
    mu = ResonantController().mu
    L_pid, L_res = pid_loop(GRID, S, gains), resonant_loop(GRID, S, S_orders, mu)
    print(f"tuned PID gains (Kp, Ki, Kd) = ({gains[0]:.4g}, {gains[1]:.4g}, {gains[2]:.4g}); resonant mu = {mu}")
    print("| f [Hz] | abs(S) [N] | arg S [deg] | abs(L) PID | arg L PID [deg] | PID sensitivity [dB] "
          "| resonant sensitivity [dB] |")
    print("|---|---|---|---|---|---|---|")
    for fs in SHOW:
        i = int(np.argmin(np.abs(GRID - fs)))
        print(f"| {GRID[i]:.0f} | {abs(S[i]):.2f} | {np.degrees(np.angle(S[i])):.0f} | {abs(L_pid[i]):.2f} "
              f"| {np.degrees(np.angle(L_pid[i])):.0f} | {sens_db(L_pid[i]):+.1f} | {sens_db(L_res[i]):+.1f} |")
    for name, L in (("PID", L_pid), ("resonant", L_res)):
        i = int(np.argmax(sens_db(L)))
        print(f"{name}: sensitivity peak {sens_db(L[i]):+.1f} dB at {GRID[i]:.1f} Hz; "
              f"Bode mean of the sensitivity over 0-500 Hz {bode_mean(GRID, L):+.2f} dB")
    # the loop analysis against episodes: the sensitivity at 25 and 50 Hz is the order's reduction
    pred = -sens_db(pid_loop(np.array([F2, 2 * F2]), np.array([S_orders[1], S_orders[2]]), gains))
    sim = simulated_orders(PIDController(*gains))
    print(f"PID at 750 rpm: 2nd / 4th order reduction predicted {pred[0]:.1f} / {pred[1]:.1f} dB, "
          f"simulated {sim[0]:.1f} / {sim[1]:.1f} dB (the resonant loop's prediction is infinite: a notch)")
    print("| mu | resonant sensitivity peak [dB] | at [Hz] | Bode mean [dB] | simulated 2nd / 4th order [dB] |")
    print("|---|---|---|---|---|")
    for m in (0.002, 0.005, 0.01, 0.015, 0.02, 0.03):
        L = resonant_loop(GRID, S, S_orders, m)
        i = int(np.argmax(sens_db(L)))
        sim = simulated_orders(ResonantController(mu=m))
        print(f"| {m} | {sens_db(L[i]):+.1f} | {GRID[i]:.1f} | {bode_mean(GRID, L):+.2f} "
              f"| {sim[0]:.1f} / {sim[1]:.1f} |")
    if figure:
        draw(GRID, S, L_pid, L_res)


def draw(f: np.ndarray, S: np.ndarray, L_pid: np.ndarray, L_res: np.ndarray) -> None:
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(6.4, 6.6))
    axes[0].loglog(f, np.abs(S), "k")
    axes[0].set_ylabel("|S| [N per unit u]")
    axes[1].semilogx(f, np.degrees(np.unwrap(np.angle(S))), "k")
    axes[1].set_ylabel("arg S [deg]")
    axes[2].semilogx(f, sens_db(L_pid), label="tuned PID")
    axes[2].semilogx(f, np.maximum(sens_db(L_res), -45), label="resonant, mu = 0.01 (2nd, 4th orders)")
    axes[2].axhline(0, color="k", lw=0.6)
    axes[2].set(ylabel="sensitivity |1/(1+L)| [dB]", xlabel="frequency [Hz]", ylim=(-45, 25))
    axes[2].legend(fontsize=8)
    for ax in axes:
        ax.grid(True, which="both", alpha=0.3)
        for fo in (F2, 2 * F2):
            ax.axvline(fo, color="tab:red", lw=0.6, alpha=0.5)
    axes[0].set_title("identified model: secondary path and sensitivity at idle (25 Hz)")
    fig.tight_layout()
    FIGURE.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(FIGURE, dpi=90)
    plt.close(fig)
    print(f"wrote {FIGURE}")


if __name__ == "__main__":
    main(figure="--no-figure" not in sys.argv)
