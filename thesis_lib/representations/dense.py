"""The dense representation of SL-DML (thesis §3.3.4 and §5.3.2; Memmesheimer et al., ICPR 2020).

"Each row of the resulting image corresponds to one joint, and each [column] to one sample in the
sequence. The color channels, red, green and blue, represent respectively the signals' x-, y- and
z-values. The resulting images are normalized to the range of 0 to 1 ... over the whole image to
preserve the relative magnitude of the signals." (§5.3.2; §3.3.4 swaps "column" for "channel", a
typo: the public code transposes joints x coords x frames to joints x frames x coords.)

Rows are the points of :func:`._common.point_sequence`: persons x joints for skeletons (person
1's joints, then person 2's), consecutive channel triples for IMU/CSI/MoCap signals (zero-padded).
The image is the point sequence transposed, min-max scaled over the whole image, so it is
invertible up to that normalisation (:func:`invert`): the two scalars ``lo``, ``hi`` recover the
signals exactly from a float image and to within ``(hi - lo) / 510`` from a uint8 image.
"""

from __future__ import annotations

import numpy as np

from thesis_lib.data.sample import Sample

from ._common import check_size, joint_order, minmax, point_sequence, resample, to_uint8

DTYPES = ("uint8", "float32")


def encode(points: np.ndarray) -> tuple[np.ndarray, float, float]:
    """``T x P x 3`` points -> (``P x T x 3`` image in [0, 1], lo, hi)."""
    unit, lo, hi = minmax(np.asarray(points, dtype=np.float64).transpose(1, 0, 2))
    return unit, lo, hi


def invert(image: np.ndarray, lo: float = 0.0, hi: float = 1.0) -> np.ndarray:
    """The ``T x P x 3`` points of a dense image (uint8 or float in [0, 1]) given its ``lo``, ``hi``.

    Without ``lo``/``hi`` the result is the signals up to the normalisation, in [0, 1].
    """
    unit = image.astype(np.float64) / 255.0 if image.dtype == np.uint8 else image.astype(np.float64)
    return (lo + unit * (hi - lo)).transpose(1, 0, 2)


def finish(unit: np.ndarray, dtype: str) -> np.ndarray:
    if dtype == "uint8":
        return to_uint8(unit)
    if dtype == "float32":
        return unit.astype(np.float32)
    raise ValueError(f"dtype must be one of {DTYPES}, not {dtype!r}")


def render(sample: Sample, *, width: int | None = None, order: str = "file", dtype: str = "uint8") -> np.ndarray:
    """The dense image, ``P x W x 3`` (``W`` = number of frames unless ``width`` resamples time).

    ``order="tssi"`` sorts the rows of a skeleton by the TSSI traversal (used by Chapter 6).
    ``dtype="uint8"`` gives 0..255, ``"float32"`` the exact [0, 1] image.
    """
    width = check_size("width", width)
    pts = point_sequence(sample)[:, joint_order(sample, order)]
    if width is not None:
        pts = resample(pts, width, axis=0)
    return finish(encode(pts)[0], dtype)
