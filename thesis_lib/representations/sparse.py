"""The sparse "Gimme Signals" representation (thesis §3.3.1-3.3.3; Memmesheimer et al., ICPR 2020).

Every signal of a ``T x N`` signal matrix (skeleton joint axes, IMU axes, CSI subcarriers, MoCap
marker axes; any modality) is drawn as a line into an ``H x W`` RGB image: time along the width
(frame 0 at the left edge, frame T-1 at the right edge), value along the height (larger values
higher up), all signals scaled together to the image height ("normalizing the signal length M to W
and the range of the signals N to H", §3.3).

Colour (§3.3.3): signal j gets its own hue, sampled evenly in HSV space (:func:`signal_colors`;
unique RGB triplets per signal, where the public code reused colours across joints). Local temporal
order is encoded by interpolating each line from white to its colour along the sequence: the pixel
drawn at column x has colour ``white + (c_j - white) * w(x)``, ``w(x) = w0 + (1 - w0) x / (W - 1)``.
``w0`` (``gradient_start``, 0.1) keeps the first frames visible on the white background, as the
rising alpha from 0.1 of the public code did. Where lines cross, the later signal is on top.

Rasterisation (why it is fast): a signal is a function of time, so its polyline is x-monotone and
its exact raster is one vertical run of pixels per column, from the minimum to the maximum of the
polyline over that column's time interval (its two boundary values and every sample inside). All
N x W runs are computed with numpy at once and composited with one ``np.maximum.at`` (the highest
signal index wins); no per-segment drawing calls, no matplotlib.

Signal reduction (§3.3.1, :mod:`.reduction`) is applied first when ``reduce=True``: low-variance
signals become flat lines at the value 0, keeping their colour.
"""

from __future__ import annotations

import numpy as np

from thesis_lib.data.sample import Sample

from ._common import check_size, signal_matrix
from .reduction import reduce_signals

#: Distinct fully saturated hues representable in 8-bit RGB (6 edges of the hue hexagon x 255).
_MAX_UNIQUE_HUES = 6 * 255


def hsv_to_rgb(h: np.ndarray, s: np.ndarray | float = 1.0, v: np.ndarray | float = 1.0) -> np.ndarray:
    """Vectorised HSV -> RGB in [0, 1] (hue in [0, 1))."""
    h = np.asarray(h, dtype=np.float64) % 1.0
    s = np.broadcast_to(np.asarray(s, dtype=np.float64), h.shape)
    v = np.broadcast_to(np.asarray(v, dtype=np.float64), h.shape)
    i = np.floor(h * 6.0).astype(np.int64) % 6
    f = h * 6.0 - np.floor(h * 6.0)
    p, q, t = v * (1 - s), v * (1 - f * s), v * (1 - (1 - f) * s)
    table = np.stack([np.stack(c, -1) for c in ((v, t, p), (q, v, p), (p, v, t), (p, q, v), (t, p, v), (v, p, q))])
    return table[i, np.arange(h.size).reshape(h.shape)]


def signal_colors(n: int) -> np.ndarray:
    """``n x 3`` uint8 RGB colours, one per signal, pairwise distinct.

    Hues are spaced evenly, ``h_j = j / n``, at full saturation and value. Beyond the 1,530 hues that
    8-bit RGB can tell apart, the signals are split into bands of decreasing value (brightness), so
    the colours stay unique for any ``n``.
    """
    if n < 1:
        raise ValueError("need at least one signal")
    if n <= _MAX_UNIQUE_HUES:
        bands, per_band = 1, n
    else:  # value >= 0.5 in every band leaves >= 765 distinct hues per band
        per_band = _MAX_UNIQUE_HUES // 2
        bands = -(-n // per_band)
        if bands > 127:
            raise ValueError(f"cannot give {n} signals distinct 8-bit colours")
    j = np.arange(n)
    band, k = j // per_band, j % per_band
    value = np.rint(255 * (1.0 - 0.5 * band / bands)) / 255  # integer 8-bit peaks keep hues apart
    rgb = hsv_to_rgb(k / per_band, 1.0, value)
    return np.clip(np.rint(rgb * 255), 0, 255).astype(np.uint8)


def _interp_columns(y: np.ndarray, pos: np.ndarray) -> np.ndarray:
    """Values of the T x N polylines at fractional frame positions ``pos`` -> len(pos) x N."""
    t = y.shape[0]
    if t == 1:
        return np.repeat(y, len(pos), axis=0)
    i0 = np.clip(np.floor(pos).astype(np.intp), 0, t - 2)
    w = (pos - i0)[:, None]
    return y[i0] * (1 - w) + y[i0 + 1] * w


def column_runs(y: np.ndarray, width: int) -> tuple[np.ndarray, np.ndarray]:
    """Per column, the min and max of each polyline over the column's time interval (W x N each).

    ``y`` is T x N in pixel units. Column x covers frames ``[(x - 0.5) s, (x + 0.5) s]`` with
    ``s = (T - 1) / (W - 1)``, clipped to the sequence.
    """
    t = y.shape[0]
    scale = (t - 1) / (width - 1) if width > 1 else 0.0
    x = np.arange(width + 1) - 0.5
    bounds = np.clip(x * scale, 0.0, t - 1)  # W + 1 boundary positions in frames
    yb = _interp_columns(y, bounds)
    lo = np.minimum(yb[:-1], yb[1:])
    hi = np.maximum(yb[:-1], yb[1:])
    if t > 2 and scale > 0:
        # samples strictly inside a column (only when frames outnumber columns locally)
        first = np.floor(bounds[:-1]).astype(np.intp) + 1
        last = np.ceil(bounds[1:]).astype(np.intp) - 1
        has = last >= first
        if np.any(has):
            padded = np.concatenate([y, y[-1:]], axis=0)
            idx = np.stack([first[has], last[has] + 1], axis=1).ravel()
            lo[has] = np.minimum(lo[has], np.minimum.reduceat(padded, idx, axis=0)[::2])
            hi[has] = np.maximum(hi[has], np.maximum.reduceat(padded, idx, axis=0)[::2])
    return lo, hi


def rasterize(signals: np.ndarray, height: int, width: int, colors: np.ndarray, thickness: int = 1,
              background: int = 255, gradient_start: float = 0.1, normalise: str = "global") -> np.ndarray:
    """Draw a T x N signal matrix as an ``height x width x 3`` uint8 image (see the module docstring)."""
    s = np.asarray(signals, dtype=np.float64)
    t, n = s.shape
    if normalise == "global":
        lo, hi = float(s.min()), float(s.max())
        u = (s - lo) / (hi - lo) if hi > lo else np.full_like(s, 0.5)
    elif normalise == "signal":
        lo, hi = s.min(axis=0), s.max(axis=0)
        span = np.where(hi > lo, hi - lo, 1.0)
        u = np.where(hi > lo, (s - lo) / span, 0.5)
    else:
        raise ValueError(f"normalise must be 'global' or 'signal', not {normalise!r}")
    y = (1.0 - u) * (height - 1)  # row 0 is the top: high values are drawn high
    run_lo, run_hi = column_runs(y, width)  # W x N
    half = (thickness - 1) / 2.0
    r0 = np.clip(np.floor(run_lo - half + 0.5), 0, height - 1).astype(np.int32).T  # N x W
    r1 = np.clip(np.floor(run_hi + half + 0.5), 0, height - 1).astype(np.int32).T
    lengths = (r1 - r0 + 1).ravel()
    # flat pixel index of every pixel of every run, signal-major: run start + k * width
    first = np.cumsum(lengths) - lengths
    base = (r0 * width + np.arange(width, dtype=np.int32)).ravel() - first * width
    pix = np.repeat(base, lengths) + np.arange(int(lengths.sum()), dtype=np.int64) * width
    sid = np.repeat(np.arange(n, dtype=np.int32), lengths.reshape(n, width).sum(axis=1))
    top = np.full(height * width, -1, dtype=np.int32)
    np.maximum.at(top, pix, sid)  # painter's order: the later signal wins
    # colour look-up per (signal, column): white -> colour along time
    w = gradient_start + (1.0 - gradient_start) * (np.arange(width) / max(width - 1, 1))
    lut = np.rint(255.0 + (colors[:, None, :].astype(np.float32) - 255.0) * w[None, :, None].astype(np.float32))
    lut = lut.astype(np.uint8).reshape(-1, 3)
    img = np.full((height * width, 3), background, dtype=np.uint8)
    drawn = np.flatnonzero(top >= 0)
    img[drawn] = lut[top[drawn] * width + drawn % width]
    return img.reshape(height, width, 3)


def render(sample: Sample, *, height: int = 224, width: int = 224, thickness: int = 1,
           reduce: bool = True, ratio: float = 0.2, reference: str = "max_std",
           gradient_start: float = 0.1, background: int = 255, normalise: str = "global",
           center: bool = False) -> np.ndarray:
    """The sparse representation of any sample as ``height x width x 3`` uint8 RGB.

    ``center=True`` subtracts each signal's mean first (the public code's best variant did this
    with per-axis offsets; the thesis text does not, so it is off by default).
    ``reduce``/``ratio``/``reference``: signal reduction (§3.3.1); ``normalise="global"`` scales all
    signals together (the thesis), ``"signal"`` each on its own (an ablation).
    """
    height, width, thickness = check_size("height", height, False), check_size("width", width, False), \
        check_size("thickness", thickness, False)
    s = signal_matrix(sample)
    if reduce:
        s = reduce_signals(s, ratio, reference)
    if center:
        s = s - s.mean(axis=0, keepdims=True)
    return rasterize(s, height, width, signal_colors(s.shape[1]), thickness, background, gradient_start, normalise)
