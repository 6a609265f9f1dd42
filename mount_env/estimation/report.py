"""The identification report: the paper's Figs. 5-9 and the parameter traces, as PNG files.

:func:`write_report` draws, from an :class:`~mount_env.estimation.result.IdentificationResult`:

======================  ===========================================================================
file                    content
======================  ===========================================================================
``fig5_slug1.png``      paper Fig. 5: slug-1 displacement ``x_1``, the record's simulated truth
                        against the filter's estimate (last 0.2 s), and the estimation error
                        over the whole record. Only when the record has the truth.
``fig6_slug2.png``      paper Fig. 6: the same for slug 2, ``x_2``. Only with the truth.
``fig7_xp.png``         paper Fig. 7: primary-rubber displacement ``x_p`` from the estimated slugs
                        (Eq. 2), with the engine displacement ``x`` for scale and the true
                        ``x_p`` (and the error) when the record has the truth.
``fig8_force.png``      paper Fig. 8: measured against model transmitted force (last 0.2 s) and
                        the residual over the whole record; the fit error in the title.
``fig9_stiffness.png``  paper Fig. 9: dynamic stiffness [N/mm] and loss angle [deg] of the
                        identified model, the initial guess and (if given) the truth, against the
                        record's own H1 estimate of ``F_T/x`` at the frequencies where its
                        coherence exceeds 0.9; the coherence below.
``parameters.png``      each identified parameter's estimate over time with its 1-sigma band, the
                        final value and (if given) the truth; parameters the record cannot
                        determine are marked so.
======================  ===========================================================================

Every file is written atomically (:func:`mount_env.plots.save_figure`). Nothing is printed.
Displacements are drawn in mm, forces in N, parameters in SI.
"""

from __future__ import annotations

import contextlib
import dataclasses
import os
from pathlib import Path

import numpy as np

from ..model import dynamic_stiffness
from ..params import MountParams
from ..plots import _pyplot, save_figure
from .result import IdentificationResult
from .spectra import COHERENCE_THRESHOLD, INPUT_DYNAMIC_RANGE_DB, h1_coherent, h1_estimate

__all__ = ["REPORT_FILES", "ZOOM_SECONDS", "write_report"]

#: The report's files, in the order they are written (fig5/fig6 need the slug truth).
REPORT_FILES = (
    "fig5_slug1.png",
    "fig6_slug2.png",
    "fig7_xp.png",
    "fig8_force.png",
    "fig9_stiffness.png",
    "parameters.png",
)
#: Length of the zoomed time window (the end of the record) [s].
ZOOM_SECONDS = 0.2

_MM = 1e3  # m -> mm
_C_TRUE = "black"  # measured / simulated truth
_C_EST = "tab:red"  # estimated / identified model
_C_TRUTH_PARAM = "tab:green"
_C_INITIAL = "0.55"
_C_H1 = "tab:blue"
_METHOD_LABEL = {"joint": "joint EKF", "paper": "per-orifice EKF (paper)"}
_STYLE = {
    "font.size": 9,
    "axes.titlesize": 10,
    "axes.labelsize": 9,
    "legend.fontsize": 8,
    "xtick.labelsize": 8,
    "ytick.labelsize": 8,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "grid.linewidth": 0.6,
    "lines.linewidth": 1.2,
    "figure.dpi": 110,
    "axes.formatter.useoffset": False,
}


def write_report(
    result: IdentificationResult,
    out_dir: str | os.PathLike,
    truth: MountParams | None = None,
) -> list[Path]:
    """Write the report's PNG files into ``out_dir`` (created if missing).

    Arguments:
        result: what the identification produced.
        out_dir: folder for the figures; existing files of the same names are replaced.
        truth: the true mount (a virtual-rig record's), drawn for comparison when given.

    Returns:
        The paths written, in the order of :data:`REPORT_FILES` (without ``fig5``/``fig6``
        when ``result.slug_true`` is None).
    """
    out = Path(out_dir)
    plt = _pyplot()
    jobs = []
    if result.slug_true is not None:
        jobs += [("fig5_slug1.png", _fig_slug, (result, 1)), ("fig6_slug2.png", _fig_slug, (result, 2))]
    jobs += [
        ("fig7_xp.png", _fig_xp, (result,)),
        ("fig8_force.png", _fig_force, (result,)),
        ("fig9_stiffness.png", _fig_stiffness, (result, truth)),
        ("parameters.png", _fig_parameters, (result, truth)),
    ]
    written: list[Path] = []
    for name, draw, args in jobs:
        path = out / name
        with plt.rc_context(_STYLE):
            fig = draw(plt, *args)
            save_figure(fig, path)  # closes the figure, also on failure
        written.append(path)
    return written


# --------------------------------------------------------------------------- helpers


@contextlib.contextmanager
def _closing_on_error(plt, fig):
    """Close ``fig`` if drawing it fails (save_figure closes it otherwise)."""
    try:
        yield fig
    except BaseException:
        plt.close(fig)
        raise


def _subtitle(result: IdentificationResult) -> str:
    method = _METHOD_LABEL.get(result.method, result.method)
    return f"{result.record}  \u2014  {method}"


def _zoom(t: np.ndarray) -> np.ndarray:
    """Mask of the last :data:`ZOOM_SECONDS` of the record (all of a short record)."""
    if t.size == 0 or t[-1] - t[0] <= 2 * ZOOM_SECONDS:
        return np.ones(t.size, dtype=bool)
    return t >= t[-1] - ZOOM_SECONDS


def _zoom_title(t: np.ndarray, zoom: np.ndarray) -> str:
    if zoom.all():
        return "the whole record"
    return f"end of the record (last {t[zoom][-1] - t[zoom][0]:.2g} s)"


def _shade_zoom(ax, t: np.ndarray, zoom: np.ndarray) -> None:
    if not zoom.all():
        ax.axvspan(t[zoom][0], t[zoom][-1], color="0.85", alpha=0.6, lw=0, label="zoomed window")


def _rms(v: np.ndarray) -> float:
    v = np.asarray(v, dtype=float)
    return float(np.sqrt(np.mean(v**2))) if v.size else float("nan")


def _pct(num: float, den: float) -> str:
    return f"{100.0 * num / den:.2g} %" if den > 0 and np.isfinite(num) else "n/a"


def _sample_rate(t: np.ndarray) -> float:
    dt = np.diff(np.asarray(t, dtype=float))
    return 1.0 / float(np.median(dt))


def _fmt(v: float, sig: int = 4) -> str:
    """``v`` to ``sig`` significant digits, without an exponent for 1e-4 <= |v| < 1e6."""
    v = float(v)
    if not np.isfinite(v):
        return str(v)
    if v == 0.0:
        return "0"
    mag = int(np.floor(np.log10(abs(v))))
    if -4 <= mag < 6:
        return f"{v:.{max(0, sig - 1 - mag)}f}"
    return f"{v:.{sig - 1}e}"


def _units() -> dict[str, tuple[str, str]]:
    """Parameter name -> (unit, meaning), from the fields of :class:`MountParams`."""
    return {
        f.name: (f.metadata.get("unit", ""), f.metadata.get("doc", ""))
        for f in dataclasses.fields(MountParams)
    }


def _finish(fig, title: str, subtitle: str, **margins) -> None:
    """Title and fixed margins (figure fractions); no tight_layout: it draws the figure twice."""
    fig.suptitle(f"{title}\n{subtitle}", fontsize=11, y=0.985)
    adjust = dict(left=0.095, right=0.975, bottom=0.08, top=0.865, hspace=0.5)
    adjust.update(margins)
    fig.subplots_adjust(**adjust)


# --------------------------------------------------------------------------- Figs. 5-6


def _fig_slug(plt, result: IdentificationResult, which: int):
    t = np.asarray(result.t, dtype=float)
    true = np.asarray(result.slug_true)[:, which - 1] * _MM
    est = np.asarray(result.slug_est)[:, 2 * (which - 1)] * _MM
    err = est - true
    zoom = _zoom(t)
    half = t >= t[0] + 0.5 * (t[-1] - t[0])
    fig, (ax_z, ax_e) = plt.subplots(2, 1, figsize=(8.0, 6.0), gridspec_kw={"height_ratios": [3, 2]})
    with _closing_on_error(plt, fig):
        ax_z.plot(t[zoom], true[zoom], color=_C_TRUE, lw=1.4, label=f"simulated $x_{which}$ (record truth)")
        ax_z.plot(t[zoom], est[zoom], color=_C_EST, lw=1.2, ls="--", label=f"estimated $x_{which}$ (filter)")
        ax_z.set_xlabel("time [s]")
        ax_z.set_ylabel(f"$x_{which}$ [mm]")
        ax_z.set_title(_zoom_title(t, zoom))
        ax_z.margins(y=0.12)
        ax_z.legend(loc="best", framealpha=0.85)
        _shade_zoom(ax_e, t, zoom)
        ax_e.plot(t, err, color=_C_EST, lw=0.8, label="estimated \u2212 simulated")
        ax_e.axhline(0.0, color="0.3", lw=0.6)
        ax_e.set_xlabel("time [s]")
        ax_e.set_ylabel("error [mm]")
        ax_e.set_xlim(t[0], t[-1])
        ax_e.set_title(
            f"estimation error over the whole record; RMS over the second half: "
            f"{_fmt(_rms(err[half]))} mm = {_pct(_rms(err[half]), _rms(true[half]))} of RMS $x_{which}$"
        )
        ax_e.legend(loc="upper right", framealpha=0.85)
        name = "first orifice (inertia track)" if which == 1 else "second orifice"
        _finish(fig, f"Fig. {4 + which} \u2014 slug displacement of the {name}: simulated vs estimated",
                _subtitle(result))
    return fig


# --------------------------------------------------------------------------- Fig. 7


def _fig_xp(plt, result: IdentificationResult):
    t = np.asarray(result.t, dtype=float)
    p = result.mount
    xp_est = np.asarray(result.x_p_est) * _MM
    x = np.asarray(result.x, dtype=float) * _MM
    xp_true = None
    if result.slug_true is not None:
        st = np.asarray(result.slug_true)
        xp_true = (p.A_1 * st[:, 0] + p.A_2 * st[:, 1]) / p.A_p * _MM
    zoom = _zoom(t)
    fig, (ax_z, ax_w) = plt.subplots(2, 1, figsize=(8.0, 6.0), gridspec_kw={"height_ratios": [3, 2]})
    with _closing_on_error(plt, fig):
        ax_z.plot(t[zoom], x[zoom], color=_C_INITIAL, lw=0.9, label="engine displacement $x$ (measured)")
        if xp_true is not None:
            ax_z.plot(t[zoom], xp_true[zoom], color=_C_TRUE, lw=1.4, label="simulated $x_p$ (record truth)")
        ax_z.plot(t[zoom], xp_est[zoom], color=_C_EST, lw=1.2, ls="--",
                  label="$x_p$ from the estimated slugs, Eq. (2)")
        ax_z.set_xlabel("time [s]")
        ax_z.set_ylabel("displacement [mm]")
        ax_z.set_title(_zoom_title(t, zoom))
        ax_z.margins(y=0.12)
        ax_z.legend(loc="best", framealpha=0.85)
        _shade_zoom(ax_w, t, zoom)
        if xp_true is not None:
            err = xp_est - xp_true
            half = t >= t[0] + 0.5 * (t[-1] - t[0])
            ax_w.plot(t, err, color=_C_EST, lw=0.8, label="estimated \u2212 simulated")
            ax_w.axhline(0.0, color="0.3", lw=0.6)
            ax_w.set_ylabel("error [mm]")
            ax_w.set_title(
                f"error over the whole record; RMS over the second half: {_fmt(_rms(err[half]))} mm "
                f"= {_pct(_rms(err[half]), _rms(xp_true[half]))} of RMS $x_p$"
            )
        else:
            ax_w.plot(t, xp_est, color=_C_EST, lw=0.6, label="$x_p$ from the estimated slugs")
            ax_w.set_ylabel("$x_p$ [mm]")
            ax_w.set_title("whole record (the record has no slug truth)")
        ax_w.set_xlabel("time [s]")
        ax_w.set_xlim(t[0], t[-1])
        ax_w.legend(loc="upper right", framealpha=0.85)
        _finish(fig, "Fig. 7 \u2014 primary-rubber displacement $x_p = (A_1 x_1 + A_2 x_2)/A_p$",
                _subtitle(result))
    return fig


# --------------------------------------------------------------------------- Fig. 8


def _fig_force(plt, result: IdentificationResult):
    t = np.asarray(result.t, dtype=float)
    F = np.asarray(result.F_T, dtype=float)
    Fm = np.asarray(result.F_T_model, dtype=float)
    res = F - Fm
    zoom = _zoom(t)
    fig, (ax_z, ax_r) = plt.subplots(2, 1, figsize=(8.0, 6.0), gridspec_kw={"height_ratios": [3, 2]})
    with _closing_on_error(plt, fig):
        ax_z.plot(t[zoom], F[zoom], color=_C_TRUE, lw=1.0, label="measured $F_T$")
        ax_z.plot(t[zoom], Fm[zoom], color=_C_EST, lw=1.2, ls="--", label="identified model $F_T$")
        ax_z.set_xlabel("time [s]")
        ax_z.set_ylabel("dynamic $F_T$ [N]")
        ax_z.set_title(_zoom_title(t, zoom))
        ax_z.margins(y=0.12)
        ax_z.legend(loc="best", framealpha=0.85)
        _shade_zoom(ax_r, t, zoom)
        ax_r.plot(t, res, color=_C_H1, lw=0.6, label="residual: measured \u2212 model")
        ax_r.axhline(0.0, color="0.3", lw=0.6)
        ax_r.set_xlabel("time [s]")
        ax_r.set_ylabel("residual [N]")
        ax_r.set_xlim(t[0], t[-1])
        ax_r.set_title(f"residual over the whole record (RMS {_fmt(_rms(res))} N, "
                       f"RMS measured {_fmt(_rms(F))} N)")
        ax_r.legend(loc="upper right", framealpha=0.85)
        _finish(
            fig,
            "Fig. 8 \u2014 transmitted force: measured vs identified model "
            f"(fit error {100.0 * result.fit_error:.3g} %)",
            _subtitle(result),
        )
    return fig


# --------------------------------------------------------------------------- Fig. 9


def _fig_stiffness(plt, result: IdentificationResult, truth: MountParams | None):
    t = np.asarray(result.t, dtype=float)
    fs = _sample_rate(t)
    f_h1, _, coh = h1_estimate(result.x, result.F_T, fs)
    f_c, H_c, coh_c = h1_coherent(result.x, result.F_T, fs)
    nyquist = fs / 2.0
    f_top = max(200.0, 1.1 * float(f_c.max())) if f_c.size else 200.0
    f_top = min(f_top, nyquist)
    f = np.linspace(0.0, f_top, 1200)

    fig, (ax_k, ax_l, ax_c) = plt.subplots(
        3, 1, sharex=True, figsize=(8.0, 8.0), gridspec_kw={"height_ratios": [3, 3, 1.8]}
    )
    with _closing_on_error(plt, fig):
        curves = [("initial guess", result.initial, dict(color=_C_INITIAL, lw=0.9))]
        if truth is not None:
            curves.append(("truth", truth, dict(color=_C_TRUTH_PARAM, lw=1.4, ls="--")))
        curves.append(("identified model", result.mount, dict(color=_C_EST, lw=1.6)))
        for label, mount, style in curves:
            K, loss = dynamic_stiffness(mount, f)
            ax_k.plot(f, K / 1e3, label=label, **style)
            ax_l.plot(f, loss, label=label, **style)
        mk = dict(ls="none", marker="o", ms=3.4, mfc="none", mec=_C_H1, mew=0.9)
        if f_c.size:
            h1_label = f"record: H1 estimate of $F_T/x$ (coherence > {COHERENCE_THRESHOLD:g})"
            ax_k.plot(f_c, np.abs(H_c) / 1e3, label=h1_label, **mk)
            ax_l.plot(f_c, np.degrees(np.angle(H_c)), label=h1_label, **mk)
        else:
            ax_k.text(0.5, 0.06, f"no frequency with coherence > {COHERENCE_THRESHOLD:g} in this record",
                      transform=ax_k.transAxes, ha="center", fontsize=8, color=_C_H1)
        ax_k.set_ylabel("dynamic stiffness $|A|$ [N/mm]")
        ax_l.set_ylabel("loss angle arg $A$ [deg]")
        ax_k.set_title("dynamic stiffness")
        ax_l.set_title("loss angle")
        ax_k.legend(loc="best")
        shown = f_h1 <= f_top
        ax_c.plot(f_h1[shown], coh[shown], color=_C_H1, lw=0.8, label="coherence $\\gamma^2$")
        ax_c.plot(f_c, coh_c, label=f"bins used (input within {INPUT_DYNAMIC_RANGE_DB:g} dB of its peak)",
                  **{**mk, "ms": 2.6})
        ax_c.axhline(COHERENCE_THRESHOLD, color="0.3", lw=0.7, ls=":", label=f"threshold {COHERENCE_THRESHOLD:g}")
        ax_c.set_ylim(-0.03, 1.08)
        ax_c.set_ylabel("$\\gamma^2$ [-]")
        ax_c.set_xlabel("frequency [Hz]")
        ax_c.legend(loc="best", ncol=3, framealpha=0.9)
        resolution = float(f_h1[1] - f_h1[0]) if f_h1.size > 1 else float("nan")
        ax_c.set_title(f"coherence of the record (Welch, Hann window, resolution {resolution:.2g} Hz)")
        ax_c.set_xlim(0.0, f_top)
        _finish(fig, "Fig. 9 \u2014 dynamic stiffness and loss angle: identified model vs record",
                _subtitle(result), top=0.885, bottom=0.07, hspace=0.3)
    return fig


# --------------------------------------------------------------------------- parameters


def _param_order(names) -> list[str]:
    names = list(names)
    first = [n for n in MountParams.UNKNOWN if n in names]
    return first + [n for n in names if n not in first]


def _fig_parameters(plt, result: IdentificationResult, truth: MountParams | None):
    tr = result.trace
    names = _param_order(tr.values.keys())
    units = _units()
    n = len(names)
    ncols = 2 if n > 3 else 1
    nrows = max(1, -(-(n + 1) // ncols)) if ncols == 2 else max(1, n)
    fig, axes = plt.subplots(nrows, ncols, figsize=(5.0 * ncols + 0.4, 2.55 * nrows + 1.0), squeeze=False)
    with _closing_on_error(plt, fig):
        flat = list(axes.ravel())
        t = np.asarray(tr.t, dtype=float)
        rows = []
        for ax, name in zip(flat, names, strict=False):  # the spare axes after them hold the table
            v = np.asarray(tr.values[name], dtype=float)
            s = np.asarray(tr.sigma.get(name, np.full(v.shape, np.nan)), dtype=float)
            s = np.where(np.isfinite(s), s, np.nan)
            final = float(getattr(result.mount, name, v[-1] if v.size else np.nan))
            s_final = float(result.sigma.get(name, s[-1] if s.size else np.nan))
            unit, doc = units.get(name, ("", ""))
            undetermined = name in result.undetermined
            if undetermined:
                ax.set_facecolor("#f4f4f4")
            ax.fill_between(t, v - s, v + s, color=_C_EST, alpha=0.18, lw=0, label="\u00b11 sigma")
            ax.plot(t, v, color=_C_EST, lw=1.2, label="estimate")
            ax.axhline(final, color=_C_EST, lw=0.9, ls=":", label=f"final {_fmt(final)}")
            refs = [final, v[0] if v.size else final]
            if np.isfinite(s_final):
                refs += [final - 2 * s_final, final + 2 * s_final]
            tv = None
            if truth is not None and hasattr(truth, name):
                tv = float(getattr(truth, name))
                ax.axhline(tv, color=_C_TRUTH_PARAM, lw=1.3, ls="--", label=f"truth {_fmt(tv)}")
                refs.append(tv)
            # y range: the estimate after its first 5 %, where it starts, the final +-2 sigma
            # and the truth; an early transient beyond that is clipped by the axes.
            late = v[int(0.05 * v.size):]
            span = np.concatenate([late[np.isfinite(late)], np.asarray(refs, dtype=float)])
            span = span[np.isfinite(span)]
            if span.size:
                lo, hi = float(span.min()), float(span.max())
                pad = 0.08 * (hi - lo) if hi > lo else 0.05 * abs(hi) + 1e-12
                ax.set_ylim(lo - pad, hi + pad)
            if t.size > 1:
                ax.set_xlim(t[0], t[-1])
            ax.set_title(f"${_tex(name)}$: {doc}" if doc else f"${_tex(name)}$")
            ax.set_ylabel(f"${_tex(name)}$ [{unit}]")
            ax.set_xlabel("time [s]")
            ax.legend(loc="upper right", fontsize=7, framealpha=0.85)
            if undetermined:
                ax.text(0.5, 0.5, "not determined by this record", transform=ax.transAxes,
                        fontsize=9, color="0.15", ha="center", va="center", zorder=5,
                        bbox=dict(boxstyle="round,pad=0.4", fc="#fff3cd", ec="#c9a227", lw=0.8, alpha=0.92))
            row = [name, _fmt(final), _fmt(s_final, 2), unit]
            if truth is not None:
                row += [_fmt(tv) if tv is not None else "-",
                        f"{100 * (final - tv) / tv:+.2f} %" if tv else "-"]
            row.append("not determined" if undetermined else "")
            rows.append(row)
        spare = flat[len(names):]
        if not names:
            flat[0].text(0.5, 0.5, "no parameter trace in this result", ha="center", va="center",
                         transform=flat[0].transAxes)
            flat[0].set_axis_off()
        elif spare:
            _summary_table(spare[0], rows, truth is not None, result)
        for ax in spare:
            ax.set_axis_off()
        _finish(fig, "Identified parameters over time (estimate with its \u00b11 sigma band)",
                _subtitle(result), left=0.08, right=0.98, top=1 - 0.85 / (2.55 * nrows + 1.0),
                bottom=0.5 / (2.55 * nrows + 1.0), hspace=0.55, wspace=0.25)
    return fig


def _summary_table(ax, rows, with_truth: bool, result: IdentificationResult) -> None:
    """The final values as a monospace table in a spare axes."""
    head = ["", "final", "1 sigma", "unit"] + (["truth", "error"] if with_truth else []) + [""]
    table = [head] + rows
    widths = [max(len(r[i]) for r in table) for i in range(len(head))]
    lines = ["  ".join(c.ljust(w) if i in (0, 3, len(head) - 1) else c.rjust(w)
                       for i, (c, w) in enumerate(zip(r, widths, strict=True))).rstrip() for r in table]
    lines.insert(1, "-" * max(len(line) for line in lines))
    extra = [f"fit error {100 * result.fit_error:.3g} %  (RMS residual / RMS measured F_T)"]
    ax.text(0.0, 0.98, "final values\n\n" + "\n".join(lines + [""] + extra), ha="left", va="top",
            family="monospace", fontsize=7.5, transform=ax.transAxes)


def _tex(name: str) -> str:
    """``k_p`` -> ``k_{p}`` for mathtext."""
    base, _, sub = name.partition("_")
    return f"{base}_{{{sub}}}" if sub else base
