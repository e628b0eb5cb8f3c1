"""Shared building blocks of the representations: signal matrices, resampling, scaling.

Conventions used by every representation module:

* A *signal matrix* is ``T x N`` (frames x signals), i.e. the transpose of the thesis's
  :math:`\\mathbf{S} \\in \\mathbb{R}^{N \\times M}` (§3.3): numpy arrays are frame-major here.
* A *point sequence* is ``T x P x 3``: skeletons give ``P = persons x joints`` rows (person-major,
  as :meth:`Sample.signals` flattens them); any other multivariate signal (IMU, CSI, MoCap) is
  grouped into consecutive triples of channels (zero-padded to a multiple of three), so that the
  three-channel encodings of Chapters 3, 5 and 6 apply to every modality.
* Images are ``H x W x 3`` with time along the width (left to right) and RGB channel order.
"""

from __future__ import annotations

import numpy as np

from thesis_lib.data.layouts import get_layout
from thesis_lib.data.sample import SIGNAL_AXES, SKELETON_AXES, Sample


def signal_matrix(sample: Sample) -> np.ndarray:
    """The ``T x N`` float64 signal matrix of a sample (any modality); NaNs become 0."""
    s = np.asarray(sample.signals(), dtype=np.float64)
    if s.ndim != 2 or s.shape[0] < 1 or s.shape[1] < 1:
        raise ValueError(f"{sample.name}: need a non-empty T x N signal matrix, got shape {s.shape}")
    return np.nan_to_num(s, nan=0.0, posinf=0.0, neginf=0.0)


def skeleton_array(sample: Sample) -> np.ndarray:
    """The ``M x T x V x 3`` float64 skeleton array; raises for non-skeleton samples."""
    if sample.axes != SKELETON_AXES:
        raise ValueError(f"{sample.name}: this representation needs a skeleton sample "
                         f"(axes {SKELETON_AXES}), got axes {sample.axes} ({sample.modality})")
    x = np.asarray(sample.data, dtype=np.float64)
    if x.shape[-1] != 3:
        raise ValueError(f"{sample.name}: expected 3-D joint coordinates, got {x.shape[-1]}")
    return np.nan_to_num(x, nan=0.0, posinf=0.0, neginf=0.0)


def point_sequence(sample: Sample) -> np.ndarray:
    """The ``T x P x 3`` point sequence of any sample (see the module docstring)."""
    if sample.axes == SKELETON_AXES and sample.data.shape[-1] == 3:
        x = skeleton_array(sample)  # M T V 3
        m, t, v, _ = x.shape
        return np.ascontiguousarray(x.transpose(1, 0, 2, 3).reshape(t, m * v, 3))
    s = signal_matrix(sample)
    t, n = s.shape
    pad = (-n) % 3
    if pad:
        s = np.concatenate([s, np.zeros((t, pad))], axis=1)
    return s.reshape(t, -1, 3)


def joint_order(sample: Sample, order: str) -> np.ndarray:
    """Row indices into :func:`point_sequence` for ``order`` = ``"file"`` or ``"tssi"``.

    ``"tssi"`` applies the layout's TSSI traversal (Yang et al. 2019) to every person; it needs a
    skeleton with a known layout.
    """
    if order == "file":
        return np.arange(point_sequence(sample).shape[1])
    if order != "tssi":
        raise ValueError(f"order must be 'file' or 'tssi', not {order!r}")
    if sample.axes != SKELETON_AXES or not sample.layout:
        raise ValueError(f"{sample.name}: the TSSI order needs a skeleton sample with a layout")
    layout = get_layout(sample.layout)
    m, _, v, _ = sample.data.shape
    if v != layout.n_joints:
        raise ValueError(f"{sample.name}: {v} joints but layout {layout.name} has {layout.n_joints}")
    tssi = np.asarray(layout.tssi_order)
    return np.concatenate([p * v + tssi for p in range(m)])


def resample(x: np.ndarray, length: int, axis: int = 0) -> np.ndarray:
    """Linear interpolation of ``x`` along ``axis`` to ``length`` samples (deterministic).

    The first and last samples are kept; ``length == x.shape[axis]`` returns ``x`` unchanged.
    This replaces the public code's unseeded random sub-sampling (§3.3.2).
    """
    length = int(length)
    if length < 1:
        raise ValueError(f"length must be >= 1, got {length}")
    x = np.asarray(x)
    n = x.shape[axis]
    if n == length:
        return x
    xm = np.moveaxis(x, axis, 0)
    if n == 1:
        out = np.repeat(xm, length, axis=0)
    else:
        pos = np.linspace(0.0, n - 1, length)
        i0 = np.minimum(np.floor(pos).astype(np.intp), n - 2)
        w = (pos - i0).reshape((-1,) + (1,) * (xm.ndim - 1))
        out = xm[i0] * (1.0 - w) + xm[i0 + 1] * w
    return np.moveaxis(out, 0, axis)


def minmax(x: np.ndarray) -> tuple[np.ndarray, float, float]:
    """``(x - lo) / (hi - lo)`` over the whole array, with ``(lo, hi)``; a constant array maps to 0."""
    lo, hi = float(np.min(x)), float(np.max(x))
    span = hi - lo
    if span <= 0:
        return np.zeros_like(x, dtype=np.float64), lo, hi
    return (x - lo) / span, lo, hi


def to_uint8(unit: np.ndarray) -> np.ndarray:
    """Map values in [0, 1] to uint8 [0, 255] (rounded)."""
    return np.clip(np.rint(unit * 255.0), 0, 255).astype(np.uint8)


def check_size(name: str, value, allow_none: bool = True) -> int | None:
    if value is None and allow_none:
        return None
    value = int(value)
    if value < 1:
        raise ValueError(f"{name} must be a positive integer, got {value}")
    return value


def as_sample(x, modality: str = "inertial") -> Sample:
    """Wrap a raw array as a Sample (``T x C`` signals or ``M x T x V x C`` skeleton); for tests/CLI."""
    if isinstance(x, Sample):
        return x
    x = np.asarray(x)
    if x.ndim == 2:
        return Sample(x, SIGNAL_AXES, modality)
    if x.ndim == 4:
        return Sample(x, SKELETON_AXES, "skeleton")
    raise ValueError(f"cannot interpret an array of shape {x.shape} as a sample")
