"""Which rows of a set of signal images carry their contrast (the fused-image diagnostic)."""

import numpy as np
import pytest

from thesis_lib.representations.contrast import temporal_contrast, variance_share

GROUPS = {"imu": slice(0, 2), "skeleton": slice(2, None)}


def _images(imu_scale: float, skl_scale: float, n: int = 50, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    x = np.full((n, 22, 16, 3), 0.5)
    x[:, :2] += imu_scale * rng.normal(size=(n, 2, 16, 3))
    x[:, 2:] += skl_scale * rng.normal(size=(n, 20, 16, 3))
    return x


def test_the_variance_share_follows_the_rows_pixel_variance():
    even = variance_share(_images(1.0, 1.0), GROUPS)
    assert even["imu"] == pytest.approx(2 / 22, abs=0.02) and sum(even.values()) == pytest.approx(1.0)
    # two rows ten times as varied as twenty: 2 * 100 / (2 * 100 + 20) of the variance
    loud = variance_share(_images(1.0, 0.1), GROUPS)
    assert loud["imu"] == pytest.approx(200 / 220, abs=0.02)


def test_constant_rows_carry_no_share_and_identical_images_are_refused():
    x = _images(1.0, 1.0)
    x[:, :2] = 0.3  # the same in every image
    assert variance_share(x, GROUPS)["imu"] == pytest.approx(0.0, abs=1e-12)
    with pytest.raises(ValueError, match="all the same"):
        variance_share(np.zeros((3, 4, 5)), {"all": slice(None)})


def test_temporal_contrast_sees_motion_not_a_level_that_differs_between_images():
    rng = np.random.default_rng(1)
    x = np.zeros((10, 2, 32))
    x[:, 0] = rng.uniform(size=(10, 1))  # one level per image: between-sample variance, no motion
    x[:, 1] = np.sin(np.linspace(0, 6, 32))  # the same motion in every image
    c = temporal_contrast(x, {"level": slice(0, 1), "motion": slice(1, 2)})
    assert c["level"] == 0.0 and c["motion"] == pytest.approx(np.sin(np.linspace(0, 6, 32)).std())
    s = variance_share(x, {"level": slice(0, 1), "motion": slice(1, 2)})
    assert s["level"] == pytest.approx(1.0)


def test_a_group_outside_the_image_is_refused():
    with pytest.raises(ValueError, match="holds no row"):
        variance_share(_images(1.0, 1.0), {"beyond": slice(30, 40)})


def test_rows_may_be_given_as_indices():
    x = _images(1.0, 0.1)
    by_index = variance_share(x, {"imu": np.array([0, 1]), "skeleton": np.arange(2, 22)})
    assert by_index == variance_share(x, GROUPS)
