"""Value scaling of the parts of a fused image: per modality to [0, 1], or the thesis's whole image."""

import numpy as np
import pytest

from thesis_lib.data.sample import SIGNAL_AXES, Sample
from thesis_lib.representations import render
from thesis_lib.representations.fusion import fuse_samples
from thesis_lib.representations.reduction import keep_mask
from thesis_lib.representations.scaling import FUSED_SCALINGS, scale_parts, unit_range


def _signals(span: float, n: int, seed: int, frames: int = 16, modality: str = "inertial") -> Sample:
    rng = np.random.default_rng(seed)
    data = rng.normal(size=(frames, n)) * (span * np.linspace(0.05, 1.0, n))  # signals of unequal spread
    return Sample(data=data.astype(np.float32), axes=SIGNAL_AXES, modality=modality)


def test_per_modality_brings_each_part_to_the_unit_range_and_whole_image_leaves_them():
    parts = [_signals(1.0, 5, 0, modality="skeleton"), _signals(300.0, 3, 1, modality="inertial")]
    per = scale_parts(parts, "per_modality")
    assert [(float(p.data.min()), float(p.data.max())) for p in per] == [(0.0, pytest.approx(1.0))] * 2
    assert all(a.data is b.data for a, b in zip(scale_parts(parts, "whole_image"), parts))
    assert FUSED_SCALINGS == ("whole_image", "per_modality")
    with pytest.raises(ValueError, match="fused scaling must be one of"):
        scale_parts(parts, "per_row")


def test_one_affine_map_per_part_so_signal_reduction_keeps_the_same_signals():
    part = _signals(50.0, 8, 2)
    np.testing.assert_array_equal(keep_mask(unit_range(part).data, 0.5), keep_mask(part.data, 0.5))


def test_per_modality_gives_the_small_unit_part_colour_in_the_dense_image():
    # metres next to deg/s: under whole-image scaling the skeleton rows are one flat colour
    parts = [_signals(1.0, 6, 3, modality="skeleton"), _signals(300.0, 6, 4, modality="inertial")]
    spread = {}
    for scaling in FUSED_SCALINGS:
        img = render("dense", fuse_samples(scale_parts(parts, scaling), length="first"), width=16, dtype="float32")
        spread[scaling] = float(np.ptp(img[:2]))  # the first two rows: skeleton signals (3 per pixel)
    assert spread["whole_image"] < 0.05 < 0.5 < spread["per_modality"]
