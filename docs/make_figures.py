"""Draw the figures of docs/ with the package's own functions.

    python docs/make_figures.py            # all figures into docs/figures/ (about 30 s on 2 cores)
    python docs/make_figures.py stiffness  # only some of them, by name

Figures (each a PNG at 100 dpi):

- ``stiffness.png``: dynamic stiffness ``|A|``, loss angle ``arg A`` and ``|B|`` over 1-200 Hz
  for the nominal and the identified mount (:mod:`mount_env.model`);
- ``iso6358.png``: the ISO 6358 flow function with its laminar end
  (:func:`mount_env.actuator.iso6358_flow`);
- ``actuator_swing.png``: chamber pressure under a 50 % square-wave command at 25, 50 and
  100 Hz (:class:`mount_env.actuator.PneumaticActuator`, dt = 0.1 ms, as ``tests/test_actuator.py``);
- ``authority.png``: the valve's largest 2nd-order force against the passive mount's, 20-200 Hz
  (the method of ``benchmarks/actuator_authority.py``, on a finer frequency grid; the
  values are printed too);
- ``episode.png``: one idle episode (seed 0) of the passive mount and of FxLMS
  (:func:`agents.rollout.run_episode`); the dB is printed too;
- ``suite.png``: the run-up and the load step (seed 0, identified model): the 2nd and 4th
  orders' force as the order tracker follows it (:func:`agents.signals.order_track`, on the
  score's windows) for the passive mount, FxLMS and the oracle; the scores are printed too.
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg", force=True)
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

OUT = Path(__file__).resolve().parent / "figures"
DPI = 100


def _save(fig, name: str, layout: bool = True) -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    if layout:
        fig.tight_layout()
    fig.savefig(OUT / name, dpi=DPI)
    plt.close(fig)
    print(f"wrote {OUT / name}")


def stiffness() -> None:
    from mount_env.model import dynamic_stiffness, transfer_B
    from mount_env.params import MountParams

    f = np.logspace(0, np.log10(200.0), 400)
    mounts = [
        ("nominal (virtual rig's mount)", MountParams.from_yaml("nominal"), "-"),
        ("identified (env default)", MountParams.from_yaml("identified"), "--"),
    ]
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(6.4, 6.4))
    for label, p, style in mounts:
        K, loss = dynamic_stiffness(p, f)
        axes[0].plot(f, K / 1e3, style, label=label)
        axes[1].plot(f, loss, style, label=label)
        axes[2].plot(f, np.abs(transfer_B(p, f)), style, label=label)
    axes[0].set_ylabel("|A| [N/mm]")
    axes[1].set_ylabel("loss angle [deg]")
    axes[2].set_ylabel("|B| [N/N]")
    axes[2].set_yscale("log")
    axes[2].set_xlabel("frequency [Hz]")
    axes[0].set_title("Mount transfer functions, F_T = A X + B F_air")
    axes[0].legend(fontsize=8)
    for ax in axes:
        ax.set_xscale("log")
        ax.grid(True, which="both", alpha=0.3)
    _save(fig, "stiffness.png")


def iso6358() -> None:
    from mount_env.actuator import iso6358_flow
    from mount_env.params import ActuatorParams

    a = ActuatorParams.from_yaml("pneumatic")
    p_hi = a.p_atm
    r = np.linspace(0.0, 1.0, 2001)
    choked = iso6358_flow(p_hi, 0.0, a.C, a.b, a.rho_0, a.r_lin)
    phi = iso6358_flow(p_hi, r * p_hi, a.C, a.b, a.rho_0, a.r_lin) / choked
    fig, (ax, ax_z) = plt.subplots(1, 2, figsize=(7.5, 3.2))
    ax.plot(r, phi)
    ax.axvline(a.b, color="0.5", ls=":", lw=1)
    ax.text(a.b + 0.01, 0.1, f"b = {a.b}", fontsize=8)
    ax.set_xlabel("pressure ratio r = p_lo / p_hi")
    ax.set_ylabel("mass flow / choked flow")
    ax.set_title("ISO 6358 flow")
    rz = 1.0 - np.linspace(0.0, 5 * a.r_lin, 501)
    phi_z = iso6358_flow(p_hi, rz * p_hi, a.C, a.b, a.rho_0, a.r_lin) / choked
    pure = np.sqrt(np.clip(1.0 - ((rz - a.b) / (1.0 - a.b)) ** 2, 0.0, None))
    ax_z.plot(1.0 - rz, phi_z, label="as simulated")
    ax_z.plot(1.0 - rz, pure, "--", label="pure ISO form")
    ax_z.axvline(a.r_lin, color="0.5", ls=":", lw=1)
    ax_z.text(a.r_lin * 1.05, 0.01, "r_lin", fontsize=8)
    ax_z.set_xlabel("1 - r (relative pressure difference)")
    ax_z.set_title("near r = 1: the laminar end")
    ax_z.legend(fontsize=8)
    for x in (ax, ax_z):
        x.grid(True, alpha=0.3)
    _save(fig, "iso6358.png")


def actuator_swing() -> None:
    from mount_env.actuator import PneumaticActuator
    from mount_env.params import ActuatorParams

    a = ActuatorParams.from_yaml("pneumatic")
    dt, duration = 1e-4, 0.4
    t = (np.arange(round(duration / dt)) + 1) * dt
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(6.4, 5.6))
    for ax, f in zip(axes, (25, 50, 100), strict=True):
        half = round(1.0 / (2.0 * f * dt))
        u = ((np.arange(t.size) // half) % 2).astype(float)
        p, _ = PneumaticActuator(a, dt).simulate(u)
        w = t > 0.2
        swing = p[w].max() - p[w].min()
        show = t > 0.32
        ax.plot(t[show] * 1e3, p[show] / 1e3, label="p_a")
        ax.fill_between(t[show] * 1e3, a.p_vac / 1e3, a.p_vac / 1e3 + 8 * u[show], step="pre",
                        color="0.85", label="valve command (1 = vacuum)")
        ax.set_ylim(a.p_vac / 1e3 - 2, a.p_atm / 1e3 + 4)
        ax.axhline(a.p_atm / 1e3, color="0.5", ls=":", lw=1)
        ax.axhline(a.p_vac / 1e3, color="0.5", ls=":", lw=1)
        ax.set_title(f"{f} Hz square wave: swing {swing / 1e3:.1f} kPa peak-to-peak", fontsize=9)
        ax.set_ylabel("p_a [kPa abs]")
        ax.grid(True, alpha=0.3)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=2, fontsize=8)
    axes[-1].set_xlabel("time [ms]")
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    _save(fig, "actuator_swing.png", layout=False)


def authority() -> None:
    from agents.passive import PassiveController
    from agents.rollout import run_episode
    from agents.secondary_path import fixed_rpm_scenario, secondary_path
    from agents.signals import order_amplitude

    freqs = np.array([20, 25, 30, 35, 40, 45, 50, 55, 60, 65, 70, 75, 80, 90, 100, 120, 150, 175, 200.0])
    valve, passive = [], []
    for f2 in freqs:
        S = secondary_path(float(f2), base="runup-full")
        ep = run_episode(PassiveController(), seed=0, scenario=fixed_rpm_scenario("runup-full", 30.0 * float(f2)))
        h = ep.F_T.size // 2
        valve.append(0.5 * abs(S))
        passive.append(abs(order_amplitude(ep.F_T[h:], ep.phase[h:], 1)))
    valve, passive = np.array(valve), np.array(passive)
    ratio = valve / passive
    print("2nd order [Hz] | valve's largest 2nd-order force [N] | passive 2nd-order force [N] | ratio")
    for row in zip(freqs, valve, passive, ratio, strict=True):
        print("{:.0f} | {:.2f} | {:.2f} | {:.3f}".format(*row))
    best = np.where(ratio >= 1, np.nan, -20 * np.log10(np.clip(1 - ratio, 1e-12, None)))
    fig, (ax, ax_r) = plt.subplots(2, 1, sharex=True, figsize=(6.4, 5.2))
    ax.semilogy(freqs, valve, "o-", label="valve's largest 2nd-order force")
    ax.semilogy(freqs, passive, "s-", label="passive mount's 2nd-order force (0.1 mm)")
    ax.axvspan(20, 50, color="tab:green", alpha=0.1, label="idle band 20-50 Hz")
    ax.set_ylabel("force amplitude [N]")
    ax.legend(fontsize=8)
    ax.set_title("Actuator authority against the engine's 2nd order")
    ax_r.semilogy(freqs, ratio, "o-", color="tab:purple")
    ax_r.axhline(1.0, color="k", lw=1)
    ax_r.axvspan(20, 50, color="tab:green", alpha=0.1)
    ax_r.set_ylabel("ratio (>= 1: can cancel)")
    ax_r.set_xlabel("2nd-order frequency [Hz]")
    for f2, r, b in zip(freqs, ratio, best, strict=True):
        if r < 1 and f2 in (75, 100, 150):
            ax_r.annotate(f"best {b:.1f} dB", (f2, r), textcoords="offset points", xytext=(4, 6), fontsize=7)
    for x in (ax, ax_r):
        x.grid(True, which="both", alpha=0.3)
    _save(fig, "authority.png")


def episode() -> None:
    from agents.fxlms import FxLMSController
    from agents.passive import PassiveController
    from agents.rollout import run_episode
    from agents.signals import rms_db

    p = run_episode(PassiveController(), seed=0)
    c = run_episode(FxLMSController(), seed=0)
    t = np.arange(p.F_T.size) / p.F_T.size  # 1 s episodes
    h = p.F_T.size // 2
    db = rms_db(p.F_T[h:], c.F_T[h:])
    print(f"idle, seed 0: FxLMS {db:.1f} dB RMS against passive over the second half")
    fig, (ax, ax_u) = plt.subplots(2, 1, sharex=True, figsize=(6.4, 4.6), gridspec_kw={"height_ratios": [2, 1]})
    ax.plot(t, p.F_T - np.mean(p.F_T[h:]), lw=0.8, label="passive")
    ax.plot(t, c.F_T - np.mean(c.F_T[h:]), lw=0.8, label="FxLMS")
    ax.axvspan(0.5, 1.0, color="0.9", zorder=0, label="scored window")
    ax.set_ylabel("F_T, mean removed [N]")
    ax.set_title(f"Idle, seed 0: FxLMS {db:.1f} dB RMS below passive over the scored window", fontsize=10)
    ax.legend(fontsize=8, loc="lower right", ncol=3)
    ax_u.plot(t, c.u, lw=0.8, color="tab:orange")
    ax_u.set_ylabel("FxLMS valve u")
    ax_u.set_ylim(-0.05, 1.05)
    ax_u.set_xlabel("time in the episode [s]")
    for x in (ax, ax_u):
        x.grid(True, alpha=0.3)
    _save(fig, "episode.png")


def suite() -> None:
    from agents.fxlms import FxLMSController
    from agents.oracle import OracleController
    from agents.passive import PassiveController
    from agents.rollout import run_episode
    from agents.signals import order_track, score_db
    from mount_env.scenarios import load_scenario

    fig, axes = plt.subplots(1, 2, figsize=(9.0, 3.6))
    for ax, scenario in zip(axes, ("runup", "idle-load"), strict=True):
        p = load_scenario(scenario)[1]
        eps = {name: run_episode(ctrl, seed=0, scenario=scenario)
               for name, ctrl in (("passive", PassiveController()), ("FxLMS", FxLMSController()),
                                  ("oracle", OracleController()))}
        for name, ep in eps.items():
            # the windows the score uses (from score_from on), and the same grid before it
            c, A, _ = order_track(ep.F_T, ep.phase, anchor=int(np.searchsorted(ep.t, p.score_from)))
            rms = np.sqrt(0.5 * np.sum(np.abs(A[:, :2]) ** 2, axis=1))
            label = name
            if name != "passive":
                db = score_db(scenario, eps["passive"].F_T, eps["passive"].phase, ep.F_T, ep.phase, ep.t)
                label = f"{name}: {db:.1f} dB"
                print(f"{scenario}, seed 0: {name} {db:.1f} dB ({p.score}, from {p.score_from} s)")
            ax.semilogy(ep.t[c], rms, lw=1.0, marker=".", ms=3, label=label)
        ax.axvspan(p.score_from, p.duration, color="0.92", zorder=0)
        ax.set_xlabel("time in the episode [s]")
        ax.set_title({"runup": "runup: 600 -> 1200 rpm in 3 s",
                      "idle-load": "idle-load: compressor engages at 0.8-1.2 s"}[scenario], fontsize=10)
        ax.set_ylim(1e-4, 50.0)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8, loc="center right")
    axes[0].set_ylabel("2nd + 4th order force, RMS [N]")
    _save(fig, "suite.png")


def valve_force() -> None:
    import control as ct

    from agents.secondary_path import secondary_path
    from mount_env.linear_systems import tf_valve_force

    f = np.logspace(np.log10(5.0), np.log10(200.0), 300)
    fig, axes = plt.subplots(2, 1, sharex=True, figsize=(6.4, 5.2))
    for u0, style in ((0.25, ":"), (0.5, "-"), (0.75, "--")):
        mag, phase, _ = ct.frequency_response(tf_valve_force("identified", "pneumatic", u0), 2 * np.pi * f)
        axes[0].loglog(f, mag, style, label=f"linearised, u0 = {u0}")
        axes[1].semilogx(f, np.degrees(np.unwrap(phase)), style)
    f_meas = np.array([10.0, 15.0, 20.0, 25.0, 30.0, 40.0, 50.0, 60.0, 80.0, 100.0, 150.0, 200.0])
    S = np.array([secondary_path(float(fm), 0.5) for fm in f_meas])
    H = tf_valve_force()(2j * np.pi * f_meas)
    for fm, s, h in zip(f_meas, S, H, strict=True):
        print(f"{fm:5.0f} Hz: measured |S| {abs(s):6.2f} N, linearised {abs(h):6.2f} N "
              f"(ratio {abs(s / h):.4f}), phase difference {np.degrees(np.angle(s / h)):+.2f} deg")
    ref = np.degrees(np.unwrap(np.angle(H)))
    axes[0].loglog(f_meas, np.abs(S), "ko", ms=4, mfc="none", label="measured on the env, u0 = 0.5")
    axes[1].semilogx(f_meas, ref + np.degrees(np.angle(S / H)), "ko", ms=4, mfc="none")
    axes[0].set_ylabel("|F_T / u| [N per unit]")
    axes[1].set_ylabel("phase [deg]")
    axes[1].set_xlabel("frequency [Hz]")
    axes[0].set_title("Valve command u -> F_T, linearised about u0 (identified mount)", fontsize=10)
    axes[0].legend(fontsize=8)
    for ax in axes:
        ax.grid(True, which="both", alpha=0.3)
    _save(fig, "valve_force.png")


FIGURES = {f.__name__: f for f in (stiffness, iso6358, actuator_swing, authority, episode, suite, valve_force)}


def main(argv: list[str]) -> int:
    names = argv or list(FIGURES)
    unknown = [n for n in names if n not in FIGURES]
    if unknown:
        print(f"unknown figure(s) {', '.join(unknown)}; available: {', '.join(FIGURES)}", file=sys.stderr)
        return 2
    for n in names:
        FIGURES[n]()
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
