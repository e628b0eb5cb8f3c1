import numpy as np
import pytest

from thesis_lib.representations import dense, skeleton_dml
from thesis_lib.representations._common import point_sequence

from helpers import csi, imu, mocap, ntu_skeleton


def test_dense_layout_rows_joints_columns_frames_channels_xyz():
    s = ntu_skeleton(frames=30, persons=2)
    img = dense.render(s, dtype="float32")
    assert img.shape == (50, 30, 3)
    x = s.data
    lo, hi = x.min(), x.max()
    # person 2, joint 7, frame 11, coordinate y
    assert img[25 + 7, 11, 1] == pytest.approx((x[1, 11, 7, 1] - lo) / (hi - lo), abs=1e-6)
    assert img.min() == 0.0 and img.max() == pytest.approx(1.0)


@pytest.mark.parametrize("make", [ntu_skeleton, imu, csi, mocap])
def test_dense_round_trip(make):
    s = make()
    pts = point_sequence(s)
    unit, lo, hi = dense.encode(pts)
    assert np.allclose(dense.invert(unit, lo, hi), pts, atol=1e-12)
    img8 = dense.render(s)
    assert img8.dtype == np.uint8
    assert np.abs(dense.invert(img8, lo, hi) - pts).max() <= (hi - lo) / 510 + 1e-12
    # up to the normalisation: an affine map of the signals
    rec = dense.invert(dense.render(s, dtype="float32"))
    assert np.allclose(rec * (hi - lo) + lo, pts, atol=1e-5 * (hi - lo))


def test_dense_modalities_group_channel_triples():
    assert dense.render(imu()).shape == (2, 160, 3)
    assert dense.render(csi()).shape == (18, 192, 3)  # 52 subcarriers padded to 54
    assert dense.render(mocap()).shape == (1, 300, 3)


def test_dense_width_and_tssi_order():
    s = ntu_skeleton(frames=40, persons=1)
    assert dense.render(s, width=64).shape == (25, 64, 3)
    assert dense.render(s, order="tssi").shape == (49, 40, 3)


def test_dense_round_trip_real_ntu(real_dataset):
    from thesis_lib.data import ntu

    s = ntu.read_skeleton(real_dataset("ntu_rgbd") / "skeletons" / "S001C001P001R001A011.skeleton")
    pts = point_sequence(s)
    unit, lo, hi = dense.encode(pts)
    assert unit.shape[1] == 82
    assert np.allclose(dense.invert(unit, lo, hi), pts)


def test_skeleton_dml_block_layout():
    t, v = 12, 25
    x = np.zeros((1, t, v, 3))
    frames = np.arange(t)[:, None]
    x[0, :, :, 0] = 0 + frames + 0.0 * np.arange(v)  # x values 0..11
    x[0, :, :, 1] = 100 + frames  # y values 100..111
    x[0, :, :, 2] = 200 + frames  # z values 200..211
    s = ntu_skeleton(frames=t, persons=1).with_data(x)
    img = skeleton_dml.render(s, dtype="float32")
    assert img.shape == (v, t, 3)
    raw = img * 211.0  # lo = 0, hi = 211
    block = t // 3
    for axis in range(3):
        for i in range(block):
            for c in range(3):
                # block `axis`, pixel column i, channel c = that axis at frame 3 i + c
                assert raw[5, axis * block + i, c] == pytest.approx(axis * 100 + 3 * i + c, abs=1e-4)


def test_skeleton_dml_axis_blocks_are_independent():
    s = ntu_skeleton(frames=30, persons=1)
    base = skeleton_dml.block_layout(point_sequence(s))
    y = point_sequence(s).copy()
    y[..., 1] += np.random.default_rng(0).normal(size=y.shape[:2])
    changed = skeleton_dml.block_layout(y)
    w = 30 // 3
    assert np.array_equal(base[:, :w], changed[:, :w]) and np.array_equal(base[:, 2 * w:], changed[:, 2 * w:])
    assert not np.array_equal(base[:, w:2 * w], changed[:, w:2 * w])
    assert np.array_equal(skeleton_dml.unblock(base), point_sequence(s))


@pytest.mark.parametrize("make", [ntu_skeleton, imu, csi, mocap])
def test_skeleton_dml_pads_to_a_multiple_of_three(make):
    s = make()
    img = skeleton_dml.render(s)
    assert img.shape[1] % 3 == 0 and img.shape[1] - s.n_frames in (0, 1, 2)
    assert skeleton_dml.render(s, length=99).shape[1] == 99
    with pytest.raises(ValueError):
        skeleton_dml.render(s, length=100)
