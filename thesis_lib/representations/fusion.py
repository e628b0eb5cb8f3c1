"""Signal fusion (thesis §3.3.2): :math:`\\mathbf{S}_{\\text{fused}} = (\\mathbf{S}_1 | \\mathbf{S}_2)`.

Fusion is a concatenation of signal matrices along the signal axis after bringing them to a common
number of frames. The thesis allows "subsampling the higher frequency signals or interpolating the
lower frequency signals"; both are done here by deterministic linear interpolation
(:func:`_common.resample`), where the public code drew unseeded random frame indices.

Typical uses: skeleton | inertial (UTD-MHAD, Fig. 3.5b), person 1 | person 2 (NTU; a skeleton
sample's :meth:`~thesis_lib.data.sample.Sample.signals` already is that concatenation), hand |
objects (Simitate). Signal reduction, where wanted, is applied to each part *before* fusion
(§3.3.1), so that one sensor's scale cannot eliminate another's signals.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from thesis_lib.data.sample import SIGNAL_AXES, Sample

from ._common import resample, signal_matrix
from .reduction import reduce_signals


def common_length(lengths: Sequence[int], length: int | str = "first") -> int:
    """The target number of frames: ``"first"``, ``"min"``, ``"max"`` of ``lengths``, or an int."""
    if isinstance(length, str):
        try:
            return int({"first": lengths[0], "min": min(lengths), "max": max(lengths)}[length])
        except KeyError:
            raise ValueError(f"length must be 'first', 'min', 'max' or an int, not {length!r}") from None
    return int(length)


def fuse(matrices: Sequence[np.ndarray], length: int | str = "first", reduce: bool = False,
         ratio: float = 0.2, reference: str = "max_std") -> np.ndarray:
    """Concatenate ``T_i x N_i`` signal matrices into one ``L x sum(N_i)`` matrix.

    Each part is (optionally) reduced on its own, then linearly resampled to ``L`` frames.
    """
    if not matrices:
        raise ValueError("nothing to fuse")
    mats = [np.asarray(m, dtype=np.float64) for m in matrices]
    for m in mats:
        if m.ndim != 2:
            raise ValueError(f"signal matrices must be T x N, got shape {m.shape}")
    if reduce:
        mats = [reduce_signals(m, ratio, reference) for m in mats]
    target = common_length([m.shape[0] for m in mats], length)
    return np.concatenate([resample(m, target, axis=0) for m in mats], axis=1)


def fuse_samples(samples: Sequence[Sample], length: int | str = "first", reduce: bool = False,
                 ratio: float = 0.2, reference: str = "max_std") -> Sample:
    """Fuse several samples of one recording into one ``T x N`` signal Sample.

    Metadata (label, subject, ...) come from the first sample; ``extra["fused"]`` lists the
    modalities and signal counts of the parts, in order.
    """
    if not samples:
        raise ValueError("nothing to fuse")
    mats = [signal_matrix(s) for s in samples]
    fused = fuse(mats, length, reduce, ratio, reference)
    names: list[str] = []
    for s, m in zip(samples, mats):
        if s.channel_names and len(s.channel_names) == m.shape[1]:
            names += [f"{s.modality}:{c}" for c in s.channel_names]
        else:
            names += [f"{s.modality}:{i}" for i in range(m.shape[1])]
    first = samples[0]
    extra = dict(first.extra)
    extra["fused"] = tuple((s.modality, m.shape[1]) for s, m in zip(samples, mats))
    rate = first.rate_hz * fused.shape[0] / mats[0].shape[0] if first.rate_hz else None
    return first.with_data(fused.astype(np.float32), SIGNAL_AXES, channel_names=tuple(names),
                           layout=None, rate_hz=rate, extra=extra)
