"""Value scaling of the parts of a fused signal image (§3.3.2), before they are fused.

The thesis normalises the fused image "over the whole image to preserve the relative magnitude of
the signals" (``whole_image``). When the modalities have different units that range is set by one
of them: in UTD-MHAD the IMU (g and deg/s, spans of hundreds) leaves the skeleton (metres, spans
of about one) about 1 % of the colour range (``experiments.fused_scaling`` measures it).
``per_modality`` first maps each modality to [0, 1] with *one* affine map over all of its values,
so the relations between the joints, or between the IMU axes, stay as they are; it is not the
per-row normalisation the thesis rejected. Signal reduction (§3.3.1) compares each signal's
standard deviation with a reference of the same part, so it selects the same signals either way.

Kept out of :mod:`.fusion` so that the fusion itself stays the thesis's.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from thesis_lib.data.sample import Sample

FUSED_SCALINGS = ("whole_image", "per_modality")  # the thesis's; each modality to [0, 1] first


def unit_range(sample: Sample) -> Sample:
    """``sample`` min-max scaled to [0, 1] over all of its values (a constant one becomes 0)."""
    data = np.asarray(sample.data, dtype=np.float32)
    lo, hi = float(np.nanmin(data)), float(np.nanmax(data))
    scaled = (data - lo) / (hi - lo) if hi > lo else np.zeros_like(data)
    return sample.with_data(scaled.astype(np.float32))


def scale_parts(parts: Sequence[Sample], scaling: str) -> list[Sample]:
    """The parts of one fused image, as ``scaling`` asks (``whole_image``: unchanged)."""
    if scaling not in FUSED_SCALINGS:
        raise ValueError(f"fused scaling must be one of {FUSED_SCALINGS}, not {scaling!r}")
    return [unit_range(p) for p in parts] if scaling == "per_modality" else list(parts)


__all__ = ["FUSED_SCALINGS", "unit_range", "scale_parts"]
