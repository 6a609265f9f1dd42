"""Frames of the environments: the transmitted force against the passive mount's amplitude,
and the chamber pressure, over the last :data:`WINDOW` seconds of simulated time.

An ``rgb_array`` frame is drawn by a small NumPy rasteriser (polylines per pixel column,
a 5 x 7 bitmap font for the labels): no matplotlib, no font files, the same bytes on every
machine for the same episode, and a cost per frame that does not grow with the episode
(:class:`EpisodeTrace` keeps the window's samples only). ``human`` mode shows those frames in
one matplotlib window (:class:`HumanWindow`), the only place matplotlib is imported.

What a frame shows, top to bottom:

* ``F_T [N]``: the transmitted force at every simulation sample (blue, :data:`F_COLOUR`)
  over the grey band ``+/- sqrt(2) F_ref`` (:data:`BAND_COLOUR`), the amplitude of the
  passive mount's force whose RMS ``F_ref`` scales every reward. The axis is symmetric
  about zero and covers the band 1.5 times over, or the largest force in the window.
* ``p_a [kPa]``: the chamber pressure at each step's end (green, :data:`P_COLOUR`; the
  ``info["p_a"]`` of each step, one point per step), on an axis from the actuator's
  ``p_vac`` to ``p_atm`` (wider if the window's pressures leave it).
* ``t [s]``: the shared time axis, the :data:`WINDOW` seconds up to the last step's end
  (``0`` to :data:`WINDOW` until the episode is that long).
"""

from __future__ import annotations

import functools
import math
from typing import Any

import numpy as np

__all__ = ["WINDOW", "HEIGHT", "WIDTH", "F_COLOUR", "P_COLOUR", "BAND_COLOUR", "F_PANEL", "P_PANEL", "EpisodeTrace",
           "FrameRenderer", "HumanWindow"]

#: simulated time a frame shows, s
WINDOW: float = 0.2
#: frame size, pixels (the size of the earlier matplotlib frames: 6.4 x 4.8 in at 80 dpi)
HEIGHT, WIDTH = 384, 512
F_COLOUR = (31, 119, 180)
P_COLOUR = (44, 160, 44)
BAND_COLOUR = (222, 222, 222)
# greys as one number: filling a region with a scalar is far quicker than with an RGB triple
_BAND = BAND_COLOUR[0]
_BACKGROUND = 255
_GRID = 238
_AXIS = 60
_TEXT = 30

#: the panels' inner areas, (first row, row past the last, first column, column past the
#: last); time t is drawn in column ``x0 + floor((t - t0) / WINDOW * (x1 - x0))``
F_PANEL = (18, 186, 44, 504)
P_PANEL = (206, 346, 44, 504)


# ---------------------------------------------------------------------------- samples


class _Series:
    """Samples ``(t, y)`` in time order in one flat buffer: new ones are written at the end;
    when it is full, the samples a window still needs move to the front (the buffer doubles
    only if they do not leave room), so that appending stays O(1) per sample."""

    def __init__(self, capacity: int = 1024):
        self.t = np.empty(capacity)
        self.y = np.empty(capacity)
        self.n = 0

    def room(self, m: int, keep_from: float) -> None:
        """Make room for ``m`` samples more, keeping those from the last one at or before
        ``keep_from`` on."""
        if self.n + m <= self.t.size:
            return
        start = max(int(np.searchsorted(self.t[: self.n], keep_from, side="right")) - 1, 0)
        keep = self.n - start
        if keep + m > self.t.size // 2:
            t_new, y_new = np.empty(2 * (keep + m)), np.empty(2 * (keep + m))
        else:
            t_new, y_new = self.t, self.y
        t_new[:keep] = self.t[start : self.n]
        y_new[:keep] = self.y[start : self.n]
        self.t, self.y, self.n = t_new, y_new, keep

    def since(self, t0: float) -> tuple[np.ndarray, np.ndarray]:
        """The samples from the last one at or before ``t0`` on (views)."""
        start = max(int(np.searchsorted(self.t[: self.n], t0, side="right")) - 1, 0)
        return self.t[start : self.n], self.y[start : self.n]


class EpisodeTrace:
    """What a frame draws of one episode: ``F_T`` at each simulation sample and ``p_a`` at each
    step's end, kept for the last ``window`` seconds (buffers that do not grow with the
    episode). Times increase within an episode; :meth:`clear` it at each reset.

    Args:
        window: the time span a frame shows, s.
    """

    def __init__(self, window: float = WINDOW):
        self.window = float(window)
        self.F = _Series()
        self.p = _Series(256)

    def clear(self) -> None:
        """Forget the episode (at a reset)."""
        self.F.n = self.p.n = 0

    def add_step(self, t_sim: np.ndarray, F_T: np.ndarray, t: float, p_a: float) -> None:
        """One step: its samples' times ``t_sim`` [s] and forces ``F_T`` [N], and at its end
        ``t`` [s] the chamber pressure ``p_a`` [Pa]."""
        keep_from = t - self.window
        F, p, m = self.F, self.p, t_sim.size
        if m:
            F.room(m, keep_from)
            n = F.n
            F.t[n : n + m] = t_sim
            F.y[n : n + m] = F_T
            F.n = n + m
        p.room(1, keep_from)
        p.t[p.n] = t
        p.y[p.n] = p_a
        p.n += 1

    @property
    def t_last(self) -> float:
        """The latest time recorded, s (0 for an empty episode)."""
        last = [s.t[s.n - 1] for s in (self.F, self.p) if s.n]
        return float(max(last)) if last else 0.0


# ---------------------------------------------------------------------------- drawing


def _nice_step(raw: float) -> float:
    """The least of 1, 2, 2.5, 5 x 10^k at or above ``raw`` (> 0)."""
    mag = 10.0 ** math.floor(math.log10(raw))
    for m in (1.0, 2.0, 2.5, 5.0, 10.0):
        if m * mag >= raw * (1 - 1e-9):
            return m * mag
    return 10.0 * mag


def _label(v: float, step: float) -> str:
    """``v`` with as many decimals as ``step`` needs."""
    for d in range(7):
        if abs(round(step, d) - step) <= 1e-9 * step:
            break
    text = f"{v:.{d}f}"
    return "0" if float(text) == 0.0 else text


def _ticks(lo: float, hi: float, step: float) -> np.ndarray:
    k0, k1 = math.ceil(lo / step - 1e-9), math.floor(hi / step + 1e-9)
    return np.arange(k0, k1 + 1) * step


class FrameRenderer:
    """Draws :class:`EpisodeTrace` s into ``(HEIGHT, WIDTH, 3)`` uint8 RGB frames.

    Args:
        p_range: the pressure axis' least extent ``(p_vac, p_atm)``, Pa.
        window: the time span a frame shows, s.

    Attributes:
        span: ``(t0, t1)`` [s], the time axis of the last frame drawn.
    """

    def __init__(self, p_range: tuple[float, float], window: float = WINDOW):
        self.p_range = (float(p_range[0]), float(p_range[1]))
        self.window = float(window)
        self.span = (0.0, self.window)
        self._base = self._background()

    @staticmethod
    def _background() -> np.ndarray:
        img = np.full((HEIGHT, WIDTH, 3), _BACKGROUND, dtype=np.uint8)
        for y0, y1, x0, x1 in (F_PANEL, P_PANEL):
            img[y0 - 1, x0 - 1 : x1 + 1] = img[y1, x0 - 1 : x1 + 1] = _AXIS
            img[y0 - 1 : y1 + 1, x0 - 1] = img[y0 - 1 : y1 + 1, x1] = _AXIS
        _text(img, F_PANEL[2], 6, "F_T [N]", F_COLOUR)
        right = F_PANEL[3]
        _text(img, right, 6, "passive", _TEXT, anchor="right")
        img[5:14, right - 60 : right - 48] = _BAND
        _text(img, P_PANEL[2], P_PANEL[0] - 12, "p_a [kPa]", P_COLOUR)
        _text(img, P_PANEL[3], P_PANEL[1] + 20, "t [s]", _TEXT, anchor="right")
        return img

    def frame(self, trace: EpisodeTrace, F_ref: float) -> np.ndarray:
        """The frame of ``trace`` now: the :attr:`window` seconds up to its latest time.

        Args:
            trace: the episode's recent samples.
            F_ref: the episode's passive RMS force, N (the band is ``+/- sqrt(2) F_ref``).

        Returns:
            A new ``(HEIGHT, WIDTH, 3)`` uint8 array.
        """
        t1 = max(trace.t_last, self.window)
        t0 = t1 - self.window
        self.span = (t0, t1)
        img = self._base.copy()
        tF, F = trace.F.since(t0)
        tp, p = trace.p.since(t0)

        band = math.sqrt(2.0) * F_ref if math.isfinite(F_ref) and F_ref > 0 else 0.0
        finite = F[np.isfinite(F)]
        f_max = max(1.5 * band, float(np.abs(finite).max()) if finite.size else 0.0)
        f_step = _nice_step(f_max / 3) if f_max > 0 else 1.0
        f_top = math.ceil(f_max / f_step - 1e-9) * f_step if f_max > 0 else 3.0

        finite = p[np.isfinite(p)] / 1e3
        p_lo, p_hi = self.p_range[0] / 1e3, self.p_range[1] / 1e3
        if finite.size:
            p_lo, p_hi = min(p_lo, float(finite.min())), max(p_hi, float(finite.max()))
        p_step = _nice_step(max(p_hi - p_lo, 1e-3) / 4)
        p_lo, p_hi = math.floor(p_lo / p_step + 1e-9) * p_step, math.ceil(p_hi / p_step - 1e-9) * p_step

        t_step = _nice_step(self.window / 4)
        t_ticks = _ticks(t0, t1, t_step)
        for panel, lo, hi, step, shade in ((F_PANEL, -f_top, f_top, f_step, band),
                                           (P_PANEL, p_lo, p_hi, p_step, 0.0)):
            self._panel(img, panel, lo, hi, step, shade, self._columns(panel, t_ticks, t0))
        for c, v in zip(self._columns(P_PANEL, t_ticks, t0), t_ticks, strict=True):
            _text(img, int(c), P_PANEL[1] + 6, _label(float(v), t_step), _TEXT, anchor="centre")
        self._trace(img, F_PANEL, tF, F, t0, -f_top, f_top, F_COLOUR)
        self._trace(img, P_PANEL, tp, p / 1e3, t0, p_lo, p_hi, P_COLOUR)
        return img

    def _columns(self, panel: tuple[int, int, int, int], times: np.ndarray, t0: float) -> np.ndarray:
        x0, x1 = panel[2], panel[3]
        c = x0 + np.floor((times - t0) * ((x1 - x0) / self.window)).astype(np.intp)
        return np.clip(c, x0, x1 - 1)

    @staticmethod
    def _rows(panel: tuple[int, int, int, int], v: np.ndarray, lo: float, hi: float) -> np.ndarray:
        """Row coordinates (float, 0 at the panel's top row) of values ``v`` on an axis lo..hi."""
        h = panel[1] - panel[0]
        return (hi - v) * ((h - 1) / (hi - lo))

    def _panel(self, img: np.ndarray, panel: tuple[int, int, int, int], lo: float, hi: float, step: float,
               band: float, t_columns: np.ndarray) -> None:
        """A panel's background: the band ``+/- band`` (if > 0), grid lines at the value ticks
        and at the time ticks' columns, tick marks and the value labels."""
        y0, y1, x0, x1 = panel
        if band > 0:
            r = np.clip(np.round(self._rows(panel, np.array([-band, band]), lo, hi)).astype(int), 0, y1 - y0 - 1)
            img[y0 + r[1] : y0 + r[0] + 1, x0:x1] = _BAND
        img[y0:y1, t_columns] = _GRID
        img[y1 + 1 : y1 + 4, t_columns] = _AXIS
        ticks = _ticks(lo, hi, step)
        rows = y0 + np.round(self._rows(panel, ticks, lo, hi)).astype(int)
        for r, v in zip(rows, ticks, strict=True):
            if y0 < r < y1 - 1:
                img[r, x0:x1] = _GRID
            img[r, x0 - 4 : x0 - 1] = _AXIS
            _text(img, x0 - 6, r - 3, _label(float(v), step), _TEXT, anchor="right")

    def _trace(self, img: np.ndarray, panel: tuple[int, int, int, int], t: np.ndarray, v: np.ndarray, t0: float,
               lo: float, hi: float, colour: tuple[int, int, int]) -> None:
        """The polyline through ``(t, v)``, two pixels wide: per pixel column, the rows between
        the least and the greatest value the line takes over the column."""
        if t.size == 0:
            return
        y0, y1, x0, x1 = panel
        h, w = y1 - y0, x1 - x0
        x = (t - t0) * (w / self.window)
        r = self._rows(panel, v, lo, hi)
        edges = np.interp(np.arange(w + 1, dtype=float), x, r, left=np.nan, right=np.nan)
        low, high = np.fmin(edges[:-1], edges[1:]), np.fmax(edges[:-1], edges[1:])
        inside = (x >= 0) & (x < w)
        col = x[inside].astype(np.intp)
        np.fmin.at(low, col, r[inside])
        np.fmax.at(high, col, r[inside])
        cols = np.nonzero(~np.isnan(low))[0]
        first = np.clip(np.floor(low[cols]), 0, h - 1).astype(np.intp)
        count = np.clip(np.floor(high[cols]) + 1, 0, h - 1).astype(np.intp) - first + 1  # one row more: 2 wide
        rows = np.repeat(first - np.cumsum(count) + count, count) + np.arange(int(count.sum()))
        cols = np.repeat(cols, count)
        at = ((y0 + rows) * img.shape[1] + x0 + cols) * 3
        at = np.concatenate([at, at[cols < w - 1] + 3])  # and the column to the right
        flat = img.reshape(-1)  # (a view: the frame is contiguous)
        for channel, value in enumerate(colour):
            flat[at + channel] = value


# ---------------------------------------------------------------------------- text

# 5 x 7 glyphs of the characters the labels use
_FONT = {
    "0": (".###.", "#...#", "#..##", "#.#.#", "##..#", "#...#", ".###."),
    "1": ("..#..", ".##..", "..#..", "..#..", "..#..", "..#..", ".###."),
    "2": (".###.", "#...#", "....#", "...#.", "..#..", ".#...", "#####"),
    "3": ("#####", "...#.", "..#..", "...#.", "....#", "#...#", ".###."),
    "4": ("...#.", "..##.", ".#.#.", "#..#.", "#####", "...#.", "...#."),
    "5": ("#####", "#....", "####.", "....#", "....#", "#...#", ".###."),
    "6": ("..##.", ".#...", "#....", "####.", "#...#", "#...#", ".###."),
    "7": ("#####", "....#", "...#.", "..#..", ".#...", ".#...", ".#..."),
    "8": (".###.", "#...#", "#...#", ".###.", "#...#", "#...#", ".###."),
    "9": (".###.", "#...#", "#...#", ".####", "....#", "...#.", ".##.."),
    ".": (".....", ".....", ".....", ".....", ".....", ".##..", ".##.."),
    "-": (".....", ".....", ".....", ".###.", ".....", ".....", "....."),
    " ": (".....",) * 7,
    "[": (".###.", ".#...", ".#...", ".#...", ".#...", ".#...", ".###."),
    "]": (".###.", "...#.", "...#.", "...#.", "...#.", "...#.", ".###."),
    "_": (".....", ".....", ".....", ".....", ".....", ".....", "#####"),
    "F": ("#####", "#....", "#....", "####.", "#....", "#....", "#...."),
    "N": ("#...#", "#...#", "##..#", "#.#.#", "#..##", "#...#", "#...#"),
    "P": ("####.", "#...#", "#...#", "####.", "#....", "#....", "#...."),
    "T": ("#####", "..#..", "..#..", "..#..", "..#..", "..#..", "..#.."),
    "a": (".....", ".....", ".###.", "....#", ".####", "#...#", ".####"),
    "e": (".....", ".....", ".###.", "#...#", "#####", "#....", ".###."),
    "i": ("..#..", ".....", ".##..", "..#..", "..#..", "..#..", ".###."),
    "k": ("#....", "#....", "#..#.", "#.#..", "##...", "#.#..", "#..#."),
    "p": (".....", ".....", "####.", "#...#", "####.", "#....", "#...."),
    "s": (".....", ".....", ".####", "#....", ".###.", "....#", "####."),
    "t": (".#...", ".#...", "###..", ".#...", ".#...", ".#..#", "..##."),
    "v": (".....", ".....", "#...#", "#...#", "#...#", ".#.#.", "..#.."),
}


@functools.lru_cache(maxsize=512)
def _text_mask(s: str) -> np.ndarray:
    """The pixels of ``s`` (7 rows, 6 columns a character less the last gap), True where ink."""
    out = np.zeros((7, max(6 * len(s) - 1, 0)), dtype=bool)
    for i, ch in enumerate(s):
        out[:, 6 * i : 6 * i + 5] = np.array([[c == "#" for c in row] for row in _FONT[ch]])
    return out


def _text(img: np.ndarray, x: int, y: int, s: str, colour: int | tuple[int, int, int],
          anchor: str = "left") -> None:
    """``s`` with its top at row ``y``, starting (``left``), ending (``right``) or centred
    (``centre``) at column ``x``; moved sideways into the image where it would leave it,
    clipped at its top and bottom."""
    m = _text_mask(s)
    x = x - (m.shape[1] if anchor == "right" else m.shape[1] // 2 if anchor == "centre" else 0)
    x = min(max(x, 0), img.shape[1] - m.shape[1])
    ya, yb = max(y, 0), min(y + m.shape[0], img.shape[0])
    if ya < yb:
        img[ya:yb, x : x + m.shape[1]][m[ya - y : yb - y]] = colour


# ---------------------------------------------------------------------------- human


class HumanWindow:
    """One matplotlib window showing the frames (``render_mode="human"``): the figure is made
    at the first frame and reused (made again if it was closed). A copy or an unpickled env
    opens its own window."""

    def __init__(self) -> None:
        self._fig: Any = None
        self._image: Any = None

    def show(self, frame: np.ndarray) -> None:
        """Show ``frame`` (H, W, 3) uint8 and let the window's events run."""
        import matplotlib.pyplot as plt

        if self._fig is None or not plt.fignum_exists(self._fig.number):
            plt.ion()
            self._fig = plt.figure("HydroMount", figsize=(frame.shape[1] / 80, frame.shape[0] / 80), dpi=80)
            ax = self._fig.add_axes((0.0, 0.0, 1.0, 1.0))
            ax.set_axis_off()
            self._image = ax.imshow(frame, interpolation="nearest")
        else:
            self._image.set_data(frame)
        self._fig.canvas.draw_idle()
        plt.pause(0.001)

    def close(self) -> None:
        """Close the window, if open."""
        if self._fig is not None:
            import matplotlib.pyplot as plt

            plt.close(self._fig)
            self._fig = self._image = None

    def __getstate__(self) -> dict:
        return {}

    def __setstate__(self, state: dict) -> None:
        self._fig = self._image = None
