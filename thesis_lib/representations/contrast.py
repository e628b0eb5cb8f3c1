"""Which rows of a set of signal images carry their contrast (a diagnostic, not a representation).

A fused image stacks the rows of several modalities (S_fused = (S_imu | S_skl), §5.5.3). A trunk
trained from random initialisation for a few epochs tells images apart by much the same pixel
differences as the raw images do, so a band of rows that varies far more than the rest decides the
nearest neighbour, whatever the other rows hold. Two measures, per named group of rows:

* :func:`variance_share`: the group's share of the between-sample pixel variance (the variance over
  the images of each pixel, summed over the group's pixels), i.e. of the squared distances between
  images (the mean squared distance between two images is twice the summed variance);
* :func:`temporal_contrast`: the mean standard deviation along time (columns) of the group's rows
  inside each image, the contrast its motion has.

``scripts/probe_fused_contrast.py`` applies them to Chapter 5's fused images.
"""

from __future__ import annotations

import numpy as np


def _images(images) -> np.ndarray:
    x = np.asarray(images, dtype=np.float64)
    if x.ndim == 3:  # N x H x W, one channel
        x = x[..., None]
    if x.ndim != 4 or len(x) < 2:
        raise ValueError(f"need at least two N x H x W (x C) images of one shape, got shape {x.shape}")
    return x


def _rows(groups: dict, height: int) -> dict[str, np.ndarray]:
    """Each group's rows (a slice or integer row indices) as indices of an image ``height`` rows high."""
    rows = {}
    for name, sl in groups.items():
        r = np.arange(height)[sl]
        if not len(r):
            raise ValueError(f"row group {name!r} ({sl}) holds no row of images {height} rows high")
        rows[name] = r
    return rows


def variance_share(images, groups: dict) -> dict[str, float]:
    """Each row group's share of the between-sample pixel variance of ``images`` (N x H x W [x C]);
    ``groups`` maps a name to its rows, a slice or integer row indices."""
    x = _images(images)
    per_row = x.var(axis=0).sum(axis=tuple(range(1, x.ndim - 1)))
    total = float(per_row.sum())
    if total == 0.0:
        raise ValueError("the images are all the same: no variance to share")
    return {name: float(per_row[r].sum() / total) for name, r in _rows(groups, x.shape[1]).items()}


def temporal_contrast(images, groups: dict) -> dict[str, float]:
    """Each row group's mean standard deviation along the columns (time), over rows, channels, images."""
    x = _images(images)
    along_time = x.std(axis=2)  # N x H x C
    return {name: float(along_time[:, r].mean()) for name, r in _rows(groups, x.shape[1]).items()}


__all__ = ["variance_share", "temporal_contrast"]
