"""H1 spectra (a physics check of the estimator) and the identification report's figures."""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np
import pytest

from mount_env.estimation import report as report_mod
from mount_env.estimation.report import REPORT_FILES, write_report
from mount_env.estimation.result import IdentificationResult, ParameterTrace
from mount_env.estimation.spectra import MIN_SEGMENTS, default_nperseg, h1_coherent, h1_estimate
from mount_env.model import transfer_A
from mount_env.params import MountParams
from mount_env.plant import Plant
from mount_env.rig import RigSettings, run_rig

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
ALL = set(REPORT_FILES)
NO_SLUGS = ALL - {"fig5_slug1.png", "fig6_slug2.png"}


def make_result(rec, mount, with_slugs=True, seed=1, undetermined=("k_1",)) -> IdentificationResult:
    """An identification result built by hand from a virtual-rig record.

    The 'identified' mount is the truth with k_p 2 % high; the slug estimate is the truth
    plus a little noise; the trace converges from a 1.5x initial guess.
    """
    rng = np.random.default_rng(seed)
    traj = rec.trajectory
    t = traj.t
    x = rec.columns["x"] - rec.columns["x"].mean()
    F = rec.columns["F_T"] - rec.columns["F_T"].mean()
    identified = mount.replace(k_p=mount.k_p * 1.02)
    initial = mount.replace(**{n: 1.5 * getattr(mount, n) for n in MountParams.UNKNOWN})
    F_model = Plant(identified, float(t[1] - t[0])).simulate(x).F_T
    slug_est = traj.z + rng.normal(0.0, 0.02, traj.z.shape) * np.std(traj.z, axis=0)
    tt = t[::10]
    decay = np.exp(-tt / (0.1 * tt[-1]))
    values, sigma = {}, {}
    for n in MountParams.UNKNOWN:
        final, start = getattr(identified, n), getattr(initial, n)
        values[n] = final + (start - final) * decay
        sigma[n] = final * (0.01 + 0.5 * decay)
    sig_final = {n: float(s[-1]) for n, s in sigma.items()}
    fit = float(np.sqrt(np.mean((F - F_model) ** 2)) / np.sqrt(np.mean(F**2)))
    return IdentificationResult(
        method="joint",
        record="rig_test.csv",
        mount=identified,
        initial=initial,
        sigma=sig_final,
        fit_error=fit,
        undetermined=list(undetermined),
        identifiability={},
        t=t,
        x=x,
        F_T=F,
        F_T_model=F_model,
        slug_est=slug_est,
        slug_true=np.column_stack([traj.x_1, traj.x_2]) if with_slugs else None,
        trace=ParameterTrace(tt, values, sigma),
    )


@pytest.fixture(scope="module")
def multisine_rec(mount, actuator):
    s = RigSettings(excitation="multisine", duration=1.0, rate=5000, snr_db=40, seed=0)
    return run_rig(s, mount, actuator)


@pytest.fixture(scope="module")
def idle_rec(mount, actuator):
    s = RigSettings(excitation="idle", duration=1.0, rate=5000, snr_db=40, seed=0)
    return run_rig(s, mount, actuator)


def _is_png(path: Path) -> tuple[int, int]:
    """Check a PNG file's signature and size; return its (width, height)."""
    data = path.read_bytes()
    assert data[:8] == PNG_SIGNATURE, path
    assert len(data) > 10_000, f"{path}: suspiciously small ({len(data)} bytes)"
    assert data[12:16] == b"IHDR"
    return struct.unpack(">II", data[16:24])


# --------------------------------------------------------------------------- spectra


def test_h1_matches_the_model_transfer_function(mount, actuator):
    """Noise-free 8 s multisine: H1 = A(j 2 pi f) within 1 % and 1 degree, 10-200 Hz."""
    rate = 4000.0
    rec = run_rig(RigSettings(excitation="multisine", duration=8.0, rate=rate, snr_db=np.inf), mount, actuator)
    f, H, coh = h1_estimate(rec.columns["x"], rec.columns["F_T"], rate, band=(10.0, 200.0))
    assert f[0] >= 10.0 and f[-1] <= 200.0
    assert np.allclose(np.diff(f), 1.0)  # 1 Hz resolution for a long record
    good = coh > 0.99
    assert good.sum() >= 150  # the multisine excites every bin it has
    A = transfer_A(mount, f[good])
    assert np.max(np.abs(np.abs(H[good]) / np.abs(A) - 1.0)) < 0.01
    assert np.max(np.abs(np.degrees(np.angle(H[good] / A)))) < 1.0
    # The check can fail: a mount with another k_p is off by far more than the tolerance.
    other = transfer_A(mount.replace(k_p=1.1 * mount.k_p), f[good])
    assert np.max(np.abs(np.abs(H[good]) / np.abs(other) - 1.0)) > 0.01


def test_h1_of_a_pure_gain_is_the_gain():
    rng = np.random.default_rng(3)
    x = rng.normal(size=20_000)
    f, H, coh = h1_estimate(x, 3.0 * x, fs=1000.0)
    assert f[0] == 0.0 and f[-1] == pytest.approx(500.0)
    assert np.allclose(H, 3.0, rtol=1e-9, atol=1e-9)
    assert np.all(coh > 1 - 1e-9)
    # unrelated noise: low coherence everywhere (enough segments to tell)
    _, _, coh_noise = h1_estimate(x, rng.normal(size=x.size), fs=1000.0)
    assert np.median(coh_noise) < 0.3 and coh_noise.max() < 0.9


def test_default_segments_and_band():
    assert default_nperseg(40_000, 5000.0) == 5000  # 8 s: 1 Hz
    n3 = default_nperseg(15_000, 5000.0)  # 3 s: between 1 and 2 Hz, >= 8 segments
    assert 2500 <= n3 < 5000 and (15_000 - n3) // (n3 - n3 // 2) + 1 >= MIN_SEGMENTS
    n1 = default_nperseg(5000, 5000.0)  # 1 s: keeps 8 segments, coarser resolution
    assert (5000 - n1) // (n1 - n1 // 2) + 1 >= MIN_SEGMENTS
    assert default_nperseg(50, 5000.0) == 50  # never more than the record
    x = np.random.default_rng(0).normal(size=4000)
    f, H, coh = h1_estimate(x, x, 1000.0, nperseg=200, band=(20.0, 60.0))
    assert f[0] >= 20.0 and f[-1] <= 60.0 and f.size == H.size == coh.size == 9
    with pytest.raises(ValueError):
        h1_estimate(x, x[:-1], 1000.0)
    with pytest.raises(ValueError):
        h1_estimate(x, x, 1000.0, band=(60.0, 20.0))


def test_coherent_bins_of_an_idle_record_are_near_25_hz(idle_rec, mount):
    c = idle_rec.columns
    fc, Hc, cc = h1_coherent(c["x"], c["F_T"], 5000.0)
    assert fc.size >= 1 and np.all(cc > 0.9)
    assert np.all(np.abs(fc - 25.0) < 10.0), fc
    # what they carry is the mount's response at 25 Hz (40 dB SNR: within 2 %)
    assert np.allclose(np.abs(Hc), np.abs(transfer_A(mount, 25.0)), rtol=0.02)
    # without the input-power gate, the window's leakage passes far-off bins as coherent
    f_all, _, _ = h1_coherent(c["x"], c["F_T"], 5000.0, dynamic_range_db=300.0)
    assert np.any(np.abs(f_all - 25.0) > 10.0)


# --------------------------------------------------------------------------- report


def _spy(monkeypatch, name, collect):
    """Wrap a figure function of the report so that ``collect(fig)`` sees the figure."""
    real = getattr(report_mod, name)

    def spy(*args):
        fig = real(*args)
        collect(fig)
        return fig

    monkeypatch.setattr(report_mod, name, spy)


@pytest.fixture(scope="module")
def full_report(tmp_path_factory, multisine_rec, mount):
    """One report of a record with slug truth, drawn with the truth; what its figures held."""
    import matplotlib.pyplot as plt

    res = make_result(multisine_rec, mount, undetermined=("k_1", "c_1"))
    out = tmp_path_factory.mktemp("rep") / "new" / "report"  # created, with its parent
    seen: dict = {}

    def params(fig):
        seen["param_texts"] = {ax.get_title(): [t.get_text() for t in ax.texts] for ax in fig.axes}

    def stiffness(fig):
        seen["fig9_labels"] = [ln.get_label() for ln in fig.axes[0].get_lines()]

    before = len(plt.get_fignums())
    with pytest.MonkeyPatch.context() as mp:
        _spy(mp, "_fig_parameters", params)
        _spy(mp, "_fig_stiffness", stiffness)
        paths = write_report(res, out, truth=mount)
    seen["open_figures"] = len(plt.get_fignums()) - before
    return out, paths, seen


def test_report_writes_all_six_figures(full_report):
    out, paths, _ = full_report
    assert [p.name for p in paths] == list(REPORT_FILES)
    assert {p.name for p in out.iterdir()} == ALL  # exactly these, no temporary leftovers
    for p in paths:
        assert p.parent == out
        w, h = _is_png(p)
        assert w >= 600 and h >= 500


def test_report_closes_its_figures(full_report):
    assert full_report[2]["open_figures"] == 0


def test_fig9_draws_model_truth_initial_and_h1(full_report):
    labels = full_report[2]["fig9_labels"]
    assert {"identified model", "truth", "initial guess"} <= set(labels)
    assert any(lb.startswith("record: H1") for lb in labels)


def test_parameters_figure_marks_undetermined_ones(full_report):
    texts = full_report[2]["param_texts"]
    marked = {title.split(":")[0] for title, tx in texts.items() if "not determined by this record" in tx}
    assert marked == {"$k_{1}$", "$c_{1}$"}
    assert len([t for t in texts if t.startswith("$")]) == 5  # one panel per parameter


def test_idle_record_without_slug_truth(tmp_path, idle_rec, mount, monkeypatch):
    """Four figures (no fig5/fig6); fig9 still drawn, its H1 markers only near 25 Hz."""
    res = make_result(idle_rec, mount, with_slugs=False)
    seen = {}

    def stiffness(fig):
        seen["f"] = [np.asarray(ln.get_xdata(), float) for ln in fig.axes[0].get_lines()
                     if ln.get_label().startswith("record: H1")]

    _spy(monkeypatch, "_fig_stiffness", stiffness)
    paths = write_report(res, tmp_path)
    assert [p.name for p in paths] == [n for n in REPORT_FILES if n in NO_SLUGS]
    assert {p.name for p in tmp_path.iterdir()} == NO_SLUGS
    for p in paths:
        _is_png(p)
    (f_markers,) = seen["f"]
    assert f_markers.size >= 1
    assert np.all(np.abs(f_markers - 25.0) < 10.0), f_markers


def test_a_failing_save_leaves_no_partial_png(tmp_path, multisine_rec, mount, monkeypatch):
    """fig6 fails mid-write: no fig6 under its name (an old one is kept), no temporary file."""
    import matplotlib.figure

    res = make_result(multisine_rec, mount)
    old = PNG_SIGNATURE + b"an older, complete figure"
    (tmp_path / "fig6_slug2.png").write_bytes(old)
    real_savefig = matplotlib.figure.Figure.savefig

    def broken_savefig(self, fname, *a, **kw):
        if "fig6_slug2" in str(fname):
            Path(fname).write_bytes(PNG_SIGNATURE + b"half")  # a partial write, then failure
            raise OSError("disk full")
        return real_savefig(self, fname, *a, **kw)

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", broken_savefig)
    with pytest.raises(OSError, match="disk full"):
        write_report(res, tmp_path)
    assert {p.name for p in tmp_path.iterdir()} == {"fig5_slug1.png", "fig6_slug2.png"}
    assert (tmp_path / "fig6_slug2.png").read_bytes() == old
    _is_png(tmp_path / "fig5_slug1.png")  # the one before was written whole
