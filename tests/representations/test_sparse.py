import numpy as np
import pytest

from thesis_lib.data.sample import SIGNAL_AXES, Sample
from thesis_lib.representations import sparse
from thesis_lib.representations.reduction import keep_mask, reduce_signals, threshold

from helpers import csi, imu, mocap, ntu_skeleton


@pytest.mark.parametrize("n", [1, 2, 3, 6, 52, 150, 1530, 5000])
def test_signal_colors_are_unique(n):
    c = sparse.signal_colors(n)
    assert c.shape == (n, 3) and c.dtype == np.uint8
    assert len({tuple(row) for row in c}) == n


def _separated(n=4, frames=50):
    """n signals on disjoint value bands: no overlaps, so every colour is visible everywhere."""
    t = np.linspace(0, 1, frames)
    return np.stack([j * 10 + np.sin(2 * np.pi * t + j) for j in range(n)], axis=1)


def test_white_to_colour_gradient_along_time():
    s = _separated()
    img = sparse.rasterize(s, 200, 100, sparse.signal_colors(4), gradient_start=0.1)
    colors = sparse.signal_colors(4).astype(float)
    w = 0.1 + 0.9 * np.arange(100) / 99
    for j in range(4):
        expected = np.rint(255 + (colors[j] - 255) * w[:, None])  # per column
        for x in (0, 50, 99):
            col = img[:, x].astype(float)
            assert (np.abs(col - expected[x]).sum(1) == 0).any(), (j, x)
    # the last column shows each signal's full colour; the first is near white
    last = {tuple(p) for p in img[:, -1]}
    assert all(tuple(c) in last for c in sparse.signal_colors(4))
    drawn_first = img[:, 0][(img[:, 0] != 255).any(1)]
    assert drawn_first.min() >= 255 - 0.1 * 255 - 1


def test_line_is_continuous_and_spans_the_range():
    t = np.linspace(0, 1, 37)
    s = np.sin(6 * t)[:, None] ** 3
    img = sparse.rasterize(s, 120, 300, sparse.signal_colors(1))
    drawn = (img != 255).any(-1)
    assert drawn.any(0).all(), "every column holds part of the line"
    rows = [np.flatnonzero(drawn[:, x]) for x in range(300)]
    for a, b in zip(rows[:-1], rows[1:]):  # neighbouring runs touch or overlap
        assert a.min() <= b.max() + 1 and b.min() <= a.max() + 1
    assert drawn[0].any() and drawn[-1].any(), "min and max reach the image borders"


def test_ramp_goes_bottom_left_to_top_right():
    img = sparse.rasterize(np.linspace(0, 1, 10)[:, None], 50, 60, sparse.signal_colors(1))
    drawn = (img != 255).any(-1)
    assert drawn[49, 0] and drawn[0, 59] and not drawn[0, 0] and not drawn[49, 59]


def test_downsampling_keeps_peaks():
    s = np.zeros((1000, 1))
    s[501] = 1.0  # a one-frame spike between two columns' centres
    img = sparse.rasterize(s, 40, 50, sparse.signal_colors(1))
    assert (img[0] != 255).any(), "the spike reaches the top row"


@pytest.mark.parametrize("make", [imu, csi, mocap, ntu_skeleton])
def test_every_modality_renders_all_columns(make):
    sample = make()
    img = sparse.render(sample, height=128, width=160)
    assert img.shape == (128, 160, 3) and img.dtype == np.uint8
    assert (img != 255).any(-1).any(0).all(), "no blank columns (the public code drew blank IMU images)"


def test_one_dimensional_signal_renders():
    one = Sample(np.sin(np.linspace(0, 6, 80))[:, None], SIGNAL_AXES, "inertial")
    img = sparse.render(one, height=64, width=64)
    assert (img != 255).any(-1).sum() >= 64


def test_reduction_zeroes_exactly_the_low_variance_signals():
    t = 64
    pm = np.where(np.arange(t) % 2 == 0, 1.0, -1.0)
    stds = np.array([1.0, 0.5, 0.19, 0.21, 0.05, 0.0])
    s = pm[:, None] * stds[None, :] + np.array([3, -2, 5, 1, 0, 7.0])  # offsets do not matter
    assert threshold(s) == pytest.approx(0.2)
    keep = keep_mask(s)
    assert keep.tolist() == [True, True, False, True, False, False]
    r = reduce_signals(s)
    assert np.all(r[:, ~keep] == 0) and np.array_equal(r[:, keep], s[:, keep])
    assert r.shape == s.shape, "signals are zeroed, not removed"


def test_reduction_threshold_literal_variant():
    s = np.array([[0.0, 10.0], [1.0, 10.0]])
    assert threshold(s, 0.2, "max_abs_value") == pytest.approx(2.0)
    with pytest.raises(ValueError):
        threshold(s, 0.2, "mean")


def test_reduced_signal_keeps_its_colour_as_a_flat_line():
    t = np.linspace(0, 1, 40)
    s = np.stack([np.sin(8 * t) * 5, 0.001 * t + 2.0], axis=1)  # the second one is reduced
    img = sparse.render(Sample(s, SIGNAL_AXES, "inertial"), height=101, width=50, reduce=True)
    c1 = sparse.signal_colors(2)[1]
    rows = np.flatnonzero((img[:, -1] == c1).all(-1))
    lo, hi = s[:, 0].min(), s[:, 0].max()
    zero_row = round((1 - (0 - lo) / (hi - lo)) * 100)
    assert rows.size and abs(rows.mean() - zero_row) <= 1


def test_real_inertial_sample_renders(real_dataset):
    from thesis_lib.data import utd_mhad

    sample = utd_mhad.read_inertial(real_dataset("utd_mhad") / "Inertial" / "a1_s1_t1_inertial.mat")
    img = sparse.render(sample, reduce=False)
    assert (img != 255).any(-1).any(0).all()
    # globally scaled, the accelerometer (g) lies flat under the gyroscope (deg/s) lines; scaled
    # per signal, all six lines are visible
    img = sparse.render(sample, reduce=False, normalise="signal")
    colors = sparse.signal_colors(6).astype(float)
    w = 0.1 + 0.9 * np.arange(img.shape[1]) / (img.shape[1] - 1)
    for j in range(6):  # every signal is visible somewhere in its own colour
        expected = np.rint(255 + (colors[j] - 255) * w[:, None])  # W x 3
        assert (np.abs(img.astype(float) - expected[None]).sum(-1) == 0).any(), j
    assert (img != 255).any(-1).any(0).all()
