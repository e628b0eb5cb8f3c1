import numpy as np
import pytest

from thesis_lib.data.layouts import NTU25
from thesis_lib.representations import segmentation as seg

from helpers import imu, ntu_skeleton

#: (label in the thesis, parameters, height in px) from Tables 6.3, 6.4 and 6.5.
THESIS_HEIGHTS = [
    ("nRM TSSI 3xRGB p", dict(features="p", k=3), 147),
    ("nRM TSSI 3xRGB v", dict(features="v", k=3), 147),
    ("nRM TSSI 3xRGB a", dict(features="a", k=3), 126),
    ("nRM TSSI 3xRGB A", dict(features="A", k=3), 126),
    ("nRM TSSI 3xRGB pv", dict(features="pv", k=3), 294),
    ("nRM TSSI 3xRGB pva", dict(features="pva", k=3), 420),
    ("nRM TSSI 3xRGB pvaA", dict(features="pvaA", k=3), 546),
    ("TSSI 6xRGB p", dict(features="p", k=6), 294),
    ("TSSI 4xRGB pa", dict(features="pa", k=4), 364),
    ("4 x pa", dict(features="pa", k=4), 364),
    ("2 x pa both", dict(features="pa", k=2, second="both"), 364),
    ("hybrid", dict(features="pa", k=2, second="hybrid"), 364),
    ("sparse p", dict(features="p", encoding="sparse", k=1), 420),
    ("sparse pa", dict(features="pa", encoding="sparse", k=1), 420),
]


def test_42_angles_per_ntu_skeleton():
    tri = seg.angle_triples("ntu25")
    assert len(tri) == 42
    edges = {frozenset(e) for e in NTU25.edges}
    assert all(frozenset((a, j)) in edges and frozenset((j, b)) in edges for a, j, b in tri)
    assert all(len(NTU25.neighbours[j]) >= 2 for _, j, _ in tri)


@pytest.mark.parametrize("label,params,expected", THESIS_HEIGHTS, ids=[t[0] for t in THESIS_HEIGHTS])
def test_heights_equal_the_thesis(label, params, expected):
    assert seg.height("ntu25", **params) == expected
    s = ntu_skeleton(frames=40, persons=2)
    img = seg.render(s, normalization="nRM", order="tssi", **params)
    assert img.shape == (expected, 40, 3) and img.dtype == np.uint8


def test_kinect_order_encoding_heights_table_6_1():
    s = ntu_skeleton(frames=10, persons=1)
    for enc, k, h in (("RGB", 1, 25), ("grayC", 1, 75), ("grayJ", 1, 75), ("RGB", 3, 75)):
        assert seg.render(s, features="p", encoding=enc, k=k, order="file").shape[0] == h


def test_gray_orderings():
    t, v = 5, 25
    x = np.zeros((1, t, v, 3))
    x[0, :, :, 0] = np.arange(v)  # x = joint id
    x[0, :, :, 1] = 100 + np.arange(v)
    x[0, :, :, 2] = 200 + np.arange(v)
    s = ntu_skeleton(frames=t, persons=1).with_data(x)
    c = seg.render(s, normalization="raw", features="p", encoding="grayC", k=1, order="file")[:, 0, 0]
    j = seg.render(s, normalization="raw", features="p", encoding="grayJ", k=1, order="file")[:, 0, 0]
    assert np.all(np.diff(c.astype(int)) > 0)  # x_1..x_n, y_1..y_n, z_1..z_n is increasing here
    assert j[1] > j[0] and j[3] < j[2]  # x_1, y_1, z_1, x_2, ...
    assert sorted(c) == sorted(j)


def test_normalisations():
    s = ntu_skeleton(frames=30, persons=1)
    x = s.data[0]
    hip = 0
    assert np.allclose(seg.normalize(x, NTU25, "nP")[:, hip], 0)
    assert np.allclose(seg.normalize(x, NTU25, "nPM")[:, hip].mean(0), 0)
    r = seg.normalize(x, NTU25, "nRM")
    mean = r.mean(0)
    assert np.allclose(mean[hip], 0, atol=1e-9)
    across = mean[NTU25.index("hip_left")] - mean[NTU25.index("hip_right")]
    assert across[0] > 0 and abs(across[1]) < 1e-9  # joint 17 -> 13 is the +x axis
    # rotation only: distances preserved
    d0 = np.linalg.norm(x[:, 3] - x[:, 7], axis=-1)
    assert np.allclose(np.linalg.norm(r[:, 3] - r[:, 7], axis=-1), d0)


def test_each_feature_is_scaled_separately():
    s = ntu_skeleton(frames=50, persons=1)
    img = seg.render(s, features="pva", k=1)
    p, v, a = img[:49], img[49:98], img[98:]
    for block in (p, v, a):
        assert block.min() == 0 and block.max() == 255
    assert np.all(a[..., 0] == a[..., 1]) and np.all(a[..., 1] == a[..., 2])  # angles are grey


def test_second_skeleton_both_and_hybrid():
    one = ntu_skeleton(frames=20, persons=2)
    one = one.with_data(np.concatenate([one.data[:1], np.zeros_like(one.data[:1])]))
    both = seg.render(one, features="pa", k=2, second="both")
    hybrid = seg.render(one, features="pa", k=2, second="hybrid")
    assert np.all(both[182:] == 0)  # black where there is no second skeleton
    assert np.array_equal(hybrid[182:], hybrid[:182])  # a copy of the first
    two = ntu_skeleton(frames=20, persons=2)
    assert not np.array_equal(seg.render(two, features="pa", k=2, second="both")[182:], both[182:])


def test_skeleton_only():
    with pytest.raises(ValueError):
        seg.render(imu())
    with pytest.raises(ValueError):
        seg.render(ntu_skeleton(), features="px")


def test_real_pku_mmd_heights(real_dataset):
    from thesis_lib.data import pku_mmd

    s = pku_mmd.read_skeleton(real_dataset("pku_mmd") / "PKU_Skeleton_Renew" / "0036-L.txt")
    assert s.layout == "ntu25"
    for _, params, expected in THESIS_HEIGHTS[:9]:
        img = seg.render(s, width=300, **params)
        assert img.shape == (expected, 300, 3)
