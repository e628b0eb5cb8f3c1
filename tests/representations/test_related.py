import numpy as np
import pytest

from thesis_lib.data.layouts import LAYOUTS, NTU25
from thesis_lib.representations import related

from helpers import imu, mocap, ntu_skeleton


@pytest.mark.parametrize("name", sorted(LAYOUTS))
def test_tssi_order_covers_every_joint_along_edges(name):
    layout = LAYOUTS[name]
    order = layout.tssi_order
    assert set(order) == set(range(layout.n_joints))
    assert len(order) == 2 * layout.n_joints - 1  # every edge walked down and back up
    edges = {frozenset(e) for e in layout.edges}
    assert all(frozenset(p) in edges for p in zip(order[:-1], order[1:]))
    assert order[0] == order[-1] == layout.root


def test_tssi_ntu_starts_in_the_lower_chest():
    assert NTU25.joints[NTU25.tssi_order[0]] == "spine_mid"  # "starting in the lower chest" (§5.2)


def test_tssi_image_rows_follow_the_order():
    s = ntu_skeleton(frames=20, persons=2)
    img = related.tssi(s)
    assert img.shape == (98, 20, 3)
    dense_rows = related.to_uint8(related.minmax(s.data.transpose(0, 2, 1, 3).reshape(50, 20, 3))[0])
    order = np.concatenate([np.asarray(NTU25.tssi_order), 25 + np.asarray(NTU25.tssi_order)])
    assert np.array_equal(img, dense_rows[order])
    with pytest.raises(ValueError, match="TSSI"):
        related.tssi(imu())


def test_skepxels_hold_every_joint_once_per_patch():
    t, v = 4, 25
    x = np.broadcast_to(np.arange(v, dtype=float)[None, None, :, None], (1, t, v, 3)).copy()
    s = ntu_skeleton(frames=t, persons=1).with_data(x)
    img = related.skepxels(s, n_skepxels=4)
    assert img.shape == (4 * 5, t * 5, 3)
    values = np.rint(img[..., 0] / 255 * 24).astype(int)
    for k in range(4):
        for f in range(t):
            patch = values[k * 5:(k + 1) * 5, f * 5:(f + 1) * 5]
            assert sorted(patch.ravel()) == list(range(25))
            assert np.array_equal(patch, values[k * 5:(k + 1) * 5, :5])  # permutation fixed along a row
    perms = related.skepxel_permutations(25, 4)
    assert len({tuple(p) for p in perms}) == 4


def test_skepxels_pad_twenty_joints_and_accept_mocap():
    s = ntu_skeleton(frames=6, persons=1)
    kinect = s.with_data(s.data[:, :, :20], layout="kinect_v1_20")
    assert related.skepxels(kinect, n_skepxels=3).shape == (15, 30, 3)
    assert related.skepxels(mocap(), n_skepxels=2).shape == (2, 300, 3)


def test_skelemotion_of_a_known_motion():
    t = 10
    x = np.zeros((1, t, 25, 3))
    x[0, :, 4, 0] = np.arange(t) * 0.1  # joint 5 moves along +x at constant speed
    x[0, :, 8, 1] = np.arange(t) ** 2 * 0.01  # joint 9 accelerates along +y
    s = ntu_skeleton(frames=t, persons=1).with_data(x)
    mag = related.skelemotion_magnitude(s, order="file")
    ori = related.skelemotion_orientation(s, order="file")
    assert mag.shape == ori.shape == (25, t - 1, 3)
    assert np.all(mag[4, :, 0] == mag[4, 0, 0]) and np.all(np.diff(mag[8, :, 0].astype(int)) >= 0)
    assert mag[8, -1, 0] == 255 and mag[0].max() == 0
    assert ori[4, 0].tolist() == [0, 128, 128]  # angles 0, 90, 90 degrees to x, y, z
    assert ori[8, 0].tolist() == [128, 0, 128]
    fused = related.skelemotion_fusion(s, order="file")
    assert np.array_equal(fused, np.concatenate([mag, ori]))
    tsa = related.skelemotion_magnitude(s, distances=(1, 3), order="file")
    assert tsa.shape == (50, t - 3, 3)


def test_skelemotion_uses_tssi_rows_for_skeletons():
    s = ntu_skeleton(frames=15, persons=2)
    assert related.skelemotion_orientation(s).shape == (98, 14, 3)
    assert related.skelemotion_magnitude(imu()).shape == (2, 159, 3)
