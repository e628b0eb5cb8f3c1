"""Tests of the SYNTHETIC generators (thesis_lib.data.synthetic): defining properties, not snapshots."""

import time

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from thesis_lib.data.layouts import NTU25, get_layout
from thesis_lib.data.sample import SIGNAL_AXES, SKELETON_AXES
from thesis_lib.data.synthetic import (MetaGrid, SkeletonSpec, SyntheticInertialDataset, SyntheticSkeletonDataset,
                                       inertial_from_trajectory, preset)
from thesis_lib.data.synthetic.kinematics import body_offsets, rotation_y, rotation_yxz
from thesis_lib.data.synthetic.presets import PRESETS
from thesis_lib.data.synthetic.skeleton import View

SMALL = {"ntu60": 0.002, "ntu120": 0.001, "utd_mhad": 0.1, "aril": 0.02, "simitate": 0.01, "pku_mmd": 0.003,
         "basic_motions": 0.1}


def _first(item):
    return item["skeleton"] if isinstance(item, dict) else item


def _bone_lengths(data: np.ndarray, layout: str) -> np.ndarray:
    """(persons, frames, bones) lengths of a skeleton array."""
    e = np.array(get_layout(layout).edges)
    return np.linalg.norm(data[..., e[:, 0], :] - data[..., e[:, 1], :], axis=-1)


def _skeleton(n_classes=10, n_subjects=4, layout="ntu25", noise=0.0, **spec):
    grid = MetaGrid(n_classes=n_classes, n_subjects=n_subjects, n_cameras=3, n_replications=2)
    return SyntheticSkeletonDataset(SkeletonSpec(grid, layout=layout, noise_std=noise,
                                                 camera_yaws_deg=(-45.0, 0.0, 45.0), **spec), seed=0)


# -- determinism, laziness, metadata -----------------------------------------------------------

@pytest.mark.parametrize("name", PRESETS)
def test_same_seed_and_index_give_identical_samples(name):
    a, b = preset(name, scale=SMALL[name], seed=3), preset(name, scale=SMALL[name], seed=3)
    i = len(a) - 1
    _ = b[0]  # generating another index first must not change index i
    x, y = _first(a[i]), _first(b[i])
    assert np.array_equal(x.data, y.data)
    other = _first(preset(name, scale=SMALL[name], seed=4)[i])
    assert x.data.shape != other.data.shape or not np.allclose(x.data, other.data)


@pytest.mark.parametrize("name", PRESETS)
def test_presets_are_marked_synthetic_and_shaped_like_the_real_data(name):
    ds = preset(name, scale=SMALL[name])
    item = ds[0]
    samples = list(item.values()) if isinstance(item, dict) else [item]
    for s in samples:
        assert s.is_synthetic and s.source.startswith("synthetic:")
        assert s.dataset == f"synthetic-{name}"
        assert s.data.dtype == np.float32 and np.isfinite(s.data).all()
        if s.label_name is not None:
            assert s.label_name.startswith("synthetic ")
    expect = {"ntu60": ((2, 25, 3), "ntu25"), "ntu120": ((2, 25, 3), "ntu25"), "utd_mhad": ((1, 20, 3), "kinect_v1_20"),
              "pku_mmd": ((2, 25, 3), "ntu25")}
    s = samples[0]
    if name in expect:
        shape, layout = expect[name]
        assert s.axes == SKELETON_AXES and s.layout == layout
        assert (s.data.shape[0], *s.data.shape[2:]) == shape and s.rate_hz == 30.0
    elif name == "aril":
        assert s.axes == SIGNAL_AXES and s.data.shape == (192, 52) and s.modality == "csi"
    elif name == "simitate":
        assert s.axes == SIGNAL_AXES and s.data.shape[1] == 9 and s.rate_hz == 120.0 and s.modality == "mocap"
    elif name == "basic_motions":
        assert s.axes == SIGNAL_AXES and s.data.shape == (100, 6) and s.rate_hz == 10.0 and s.modality == "inertial"
    if name == "utd_mhad":
        imu = item["inertial"]
        assert imu.data.shape[1] == 6 and imu.rate_hz == 50.0
        assert imu.name == s.name and imu.label == s.label and imu.subject == s.subject
        # the IMU covers the skeleton's duration at its own rate
        assert abs((imu.n_frames - 1) / 50.0 - (s.n_frames - 1) / 30.0) < 0.03


def test_full_size_presets_are_cheap_and_mirror_the_real_grids():
    t = time.perf_counter()
    ntu120, ntu60 = preset("ntu120"), preset("ntu60")
    assert time.perf_counter() - t < 1.0  # nothing is generated up front
    assert len(ntu120) == 114_480 and len(ntu60) == 56_880 and len(preset("utd_mhad")) == 27 * 8 * 4
    assert len(preset("aril")) == 1394 and len(preset("pku_mmd")) == 1076 and len(preset("basic_motions")) == 80
    m = ntu120.meta
    assert set(np.unique(m["subject"])) == set(range(1, 107))
    assert set(np.unique(m["setup"])) == set(range(1, 33))
    assert set(np.unique(m["camera"])) == {1, 2, 3} and set(np.unique(m["replication"])) == {1, 2}
    assert np.all(np.bincount(m["label"]) == 114_480 // 120)
    # no two samples share all metadata
    keys = np.stack([m[k] for k in ("label", "subject", "setup", "camera", "replication")], axis=1)
    assert len(np.unique(keys, axis=0)) == len(ntu120)
    s = ntu120[12_345]
    assert (s.label, s.subject, s.setup, s.camera, s.replication) == tuple(int(m[k][12_345]) for k in
                                                                           ("label", "subject", "setup", "camera", "replication"))
    assert s.name == f"S{s.setup:03d}C{s.camera:03d}P{s.subject:03d}R{s.replication:03d}A{s.label + 1:03d}"
    aril = preset("aril").meta["split"]
    assert abs((aril == "test").mean() - 0.2) < 0.01


def test_scaled_presets_keep_every_class_and_several_subjects():
    ds = preset("ntu120", scale=0.01)
    assert len(ds) == 1145
    assert set(np.unique(ds.meta["label"])) == set(range(120))
    assert len(np.unique(ds.meta["subject"])) >= 3 and len(np.unique(ds.meta["camera"])) == 3
    small = preset("ntu60", n_classes=5, n_subjects=4, n_samples=40)
    assert len(small) == 40 and small.grid.n_classes == 5 and len(small.class_names) == 5
    assert len(preset("pku_mmd", scale=0.01)) % 3 == 0
    sim = preset("simitate", scale=0.1)
    assert set(np.unique(sim.meta["label"])) == set(range(24))


def test_bad_requests_raise():
    ds = preset("utd_mhad", modality="skeleton")
    with pytest.raises(IndexError):
        ds[len(ds)]
    assert ds[-1].name == ds[len(ds) - 1].name
    with pytest.raises(KeyError):
        preset("no_such_dataset")
    with pytest.raises(TypeError):
        preset("ntu60", no_such_parameter=1)
    with pytest.raises(ValueError):
        MetaGrid(n_classes=3, n_samples=10)  # more than the 3-cell grid


def test_iteration_streams_and_matches_indexing():
    ds = preset("basic_motions", scale=0.1)
    items = iter(ds)
    first = next(items)
    assert np.array_equal(first.data, ds[0].data)
    assert sum(1 for _ in ds) == len(ds)


# -- skeleton kinematics -------------------------------------------------------------------------

def test_rotation_matches_scipy():
    ax, ay, az = 0.3, -1.1, 0.7
    expect = Rotation.from_euler("YXZ", [ay, ax, az]).as_matrix()
    assert np.allclose(rotation_yxz(np.array(ax), np.array(ay), np.array(az)), expect)


@pytest.mark.parametrize("layout", ["ntu25", "kinect_v1_20"])
def test_bone_lengths_constant_within_a_sample(layout):
    ds = _skeleton(layout=layout, noise=0.0, n_persons=2, two_person_classes=(9,))
    for i in range(10):  # every family of the default cycle, and a two-person class
        s = ds[i]
        lengths = _bone_lengths(s.data, layout)[: s.extra["n_persons"]]
        assert np.ptp(lengths, axis=1).max() < 1e-4, (i, s.label_name)
        # something moves: the sample is not a still pose
        assert np.ptp(s.data[0], axis=0).max() > 0.05


def test_noise_jitters_bone_lengths_only_by_millimetres():
    s = _skeleton(noise=0.004)[0]
    assert 1e-4 < np.std(_bone_lengths(s.data, "ntu25")[0], axis=0).max() < 0.02


def test_body_size_scales_bone_lengths():
    ds = _skeleton(n_subjects=8)
    heights = np.array([ds.subject(k).height_m for k in range(1, 9)])
    assert np.ptp(heights) > 0.05
    lengths = []
    for k in range(1, 9):
        i = int(np.flatnonzero(ds.meta["subject"] == k)[0])
        lengths.append(_bone_lengths(ds[i].data, "ntu25")[0, 0].sum())
    # total bone length follows height (segment proportions vary by a few percent only)
    assert np.corrcoef(heights, lengths)[0, 1] > 0.9
    tall, short = np.argmax(heights), np.argmin(heights)
    assert lengths[tall] > lengths[short]
    # the model itself: bone vectors scale linearly with height
    assert np.allclose(body_offsets(2.0), 2.0 / 1.6 * body_offsets(1.6))


def test_view_rotation_preserves_bone_lengths_and_changes_coordinates():
    pose = np.cumsum(body_offsets(1.75), axis=0)[None]  # any rigid joint set will do
    pose = np.stack([pose[0], pose[0] + 0.01])
    base = View(0.0, 2.5, 1.0, 0.0, 0.0).to_camera(pose)
    for yaw in (0.5, 1.2, -2.0):
        moved = View(yaw, 2.5, 1.0, 0.05, 0.1).to_camera(pose)
        assert np.allclose(_bone_lengths(moved[:, None], "ntu25"), _bone_lengths(base[:, None], "ntu25"))
        assert not np.allclose(moved, base)
    # in the dataset: one subject seen by three cameras has the same bones at different places
    ds = _skeleton()
    idx = [int(np.flatnonzero((ds.meta["subject"] == 1) & (ds.meta["label"] == 0) & (ds.meta["camera"] == c))[0])
           for c in (1, 2, 3)]
    first = [ds[i].data[0, 0] for i in idx]
    lengths = [_bone_lengths(f[None, None], "ntu25")[0, 0] for f in first]
    assert np.allclose(lengths[0], lengths[1], atol=1e-5) and np.allclose(lengths[0], lengths[2], atol=1e-5)
    assert abs(ds[idx[0]].extra["view_yaw_deg"] - ds[idx[2]].extra["view_yaw_deg"]) > 60


def test_camera_frame_is_kinect_like():
    ds = preset("ntu120", scale=0.001)
    for i in range(0, len(ds), 17):
        s = ds[i]
        body = s.data[0]
        assert 1.3 < body[..., 2].mean() < 4.6  # depth in metres
        head, foot = body[:, NTU25.index("head"), 1], body[:, NTU25.index("foot_left"), 1]
        assert np.all(head - foot > 0.9)  # y up; nobody in these classes lies down
    two = next(ds[i] for i in range(len(ds)) if ds.meta["label"][i] in range(49, 60))
    assert two.extra["n_persons"] == 2 and np.abs(two.data[1]).sum() > 0
    one = ds[0]
    assert one.extra["n_persons"] == 1 and not np.any(one.data[1])  # absent person zero-filled


def test_left_handed_subject_mirrors_one_sided_classes():
    right_arm = next(c.label for c in _skeleton().classes if c.family == "arm_wave" and c.name.endswith("right"))
    ds = _skeleton(n_classes=right_arm + 1)
    spec_left = SkeletonSpec(ds.grid, noise_std=0.0, camera_yaws_deg=(-45.0, 0.0, 45.0), left_handed_rate=1.0)
    lefty = SyntheticSkeletonDataset(spec_left, seed=0)
    i = right_arm
    wr, wl = NTU25.index("wrist_right"), NTU25.index("wrist_left")

    def travel(s, j):
        return np.linalg.norm(np.diff(s.data[0, :, j], axis=0), axis=1).sum()

    assert travel(ds[i], wr) > 2 * travel(ds[i], wl)
    assert travel(lefty[i], wl) > 2 * travel(lefty[i], wr)


# -- inertial --------------------------------------------------------------------------------------

def test_static_sensor_reads_one_g_in_any_orientation():
    t = 50
    rot = np.broadcast_to(Rotation.from_euler("xyz", [0.4, -1.0, 2.0]).as_matrix(), (t, 3, 3))
    acc, gyro = inertial_from_trajectory(np.ones((t, 3)), rot, 50.0)
    assert np.allclose(np.linalg.norm(acc, axis=1), 1.0)
    assert np.allclose(acc, rot[0].T @ np.array([0.0, 1.0, 0.0]))  # gravity reaction points up
    assert np.allclose(gyro, 0.0, atol=1e-9)


def test_gyro_and_accelerometer_of_known_motions():
    rate, t = 100.0, np.arange(200) / 100.0
    omega = np.radians(90.0)  # 90 deg/s about the world vertical
    r0 = Rotation.from_euler("xz", [0.3, 0.5]).as_matrix()
    rot = rotation_y(omega * t) @ r0
    radius = 0.4
    pos = radius * np.stack([np.cos(omega * t), np.zeros_like(t), -np.sin(omega * t)], axis=1)
    acc, gyro = inertial_from_trajectory(pos, rot, rate)
    assert np.allclose(gyro, np.degrees(omega) * (r0.T @ np.array([0.0, 1.0, 0.0])), atol=1e-6)
    # centripetal acceleration omega^2 r towards the axis, plus the gravity reaction
    world = np.einsum("tab,tb->ta", rot, acc) * 9.80665
    expect = -omega ** 2 * pos + np.array([0.0, 9.80665, 0.0])
    assert np.allclose(world[2:-2], expect[2:-2], atol=1e-3)
    # a straight-line constant acceleration of 2 m/s^2, sensor aligned with the world
    pos = np.stack([t ** 2, np.zeros_like(t), np.zeros_like(t)], axis=1)
    acc, _ = inertial_from_trajectory(pos, np.broadcast_to(np.eye(3), (200, 3, 3)), rate)
    assert np.allclose(acc, [2.0 / 9.80665, 1.0, 0.0])


def test_imu_from_a_still_subject_is_gravity_and_a_moving_wrist_is_not():
    grid = MetaGrid(n_classes=2, n_subjects=2)
    skel = SyntheticSkeletonDataset(SkeletonSpec(grid, families=("idle", "arm_wave"), side="right", noise_std=0.0), seed=1)
    imu = SyntheticInertialDataset(skel, rate_hz=50.0, acc_noise_g=0, gyro_noise_dps=0, acc_bias_g=0, gyro_bias_dps=0)
    still, wave = imu[0].data, imu[1].data
    assert np.allclose(np.linalg.norm(still[:, :3], axis=1), 1.0, atol=0.02)
    assert np.abs(still[:, 3:]).max() < 10.0
    assert np.linalg.norm(wave[:, :3], axis=1).std() > 0.1 and np.abs(wave[:, 3:]).max() > 50.0
    # a sample starts at rest: gravity only
    assert abs(np.linalg.norm(wave[0, :3]) - 1.0) < 0.3
    assert imu[1].extra["sensor_site"] == "wrist_right"


def test_paired_modalities_share_the_performance():
    pair_ds = preset("utd_mhad", scale=0.1)
    a, b = pair_ds[3], pair_ds.modalities["inertial"][3]
    assert np.array_equal(a["inertial"].data, b.data)
    assert np.array_equal(a["skeleton"].data, pair_ds.skeleton[3].data)
    legs = preset("utd_mhad", modality="inertial")
    assert legs[22].extra["sensor_position"] == "thigh" and legs[0].extra["sensor_position"] == "wrist"


# -- separability ------------------------------------------------------------------------------------

def _nearest_centroid_accuracy(features, labels, train):
    classes = np.unique(labels[train])
    mu = np.stack([features[train & (labels == c)].mean(axis=0) for c in classes])
    sd = features[train].std(axis=0) + 1e-6
    d = (((features[~train, None, :] - mu[None]) / sd) ** 2).sum(axis=-1)
    return float((classes[d.argmin(axis=1)] == labels[~train]).mean())


def _skeleton_features(s):
    x = s.data[0] - s.data[0, :, :1]  # relative to the pelvis
    return np.concatenate([x.mean(axis=0).ravel(), x.std(axis=0).ravel()])


def test_skeleton_classes_separable_by_nearest_centroid():
    ds = preset("ntu60", n_classes=12, n_subjects=6, n_samples=12 * 12)
    feats = np.stack([_skeleton_features(s) for s in ds])
    train = ds.meta["subject"] % 2 == 1  # cross-subject
    acc = _nearest_centroid_accuracy(feats, ds.meta["label"], train)
    assert acc > 3 / 12, acc  # well above chance (1/12)


def test_other_modalities_separable_by_nearest_centroid():
    def feats(x):
        return np.concatenate([x.mean(axis=0), x.std(axis=0), np.abs(np.diff(x, axis=0)).mean(axis=0)])

    imu = preset("utd_mhad", modality="inertial", n_classes=8)
    f = np.stack([feats(s.data) for s in imu])
    assert _nearest_centroid_accuracy(f, imu.meta["label"], imu.meta["subject"] % 2 == 1) > 3 / 8
    def csi_feats(x):  # motion energy and mean amplitude over 16 time bins, gain-normalised
        x = x / x.mean()
        energy = np.abs(np.diff(x, axis=0, append=x[-1:])).mean(axis=1)
        return np.concatenate([10 * energy.reshape(16, -1).mean(axis=1), x.mean(axis=1).reshape(16, -1).mean(axis=1)])

    csi = preset("aril", n_samples=480)
    f = np.stack([csi_feats(s.data) for s in csi])
    assert _nearest_centroid_accuracy(f, csi.meta["label"], csi.meta["split"] == "train") > 2 / 6
    mocap = preset("simitate", scale=0.06)
    f = np.stack([feats(s.data) for s in mocap])
    assert _nearest_centroid_accuracy(f, mocap.meta["label"], mocap.meta["split"] == "train") > 3 / 24


# -- untrimmed -----------------------------------------------------------------------------------------

def test_untrimmed_segments_are_inside_and_disjoint_and_shared_by_views():
    ds = preset("pku_mmd", scale=0.003, instances=(4, 8), gap_frames=(10, 40))
    views = [ds[i] for i in range(3)]
    for s in views:
        seg = s.extra["segments"]
        assert seg.dtype == np.int64 and seg.shape[1] == 4 and 4 <= len(seg) <= 8
        assert np.all(seg[:, 1] >= 0) and np.all(seg[:, 2] <= s.n_frames) and np.all(seg[:, 1] < seg[:, 2])
        assert np.all(seg[1:, 1] >= seg[:-1, 2])  # sorted, non-overlapping
        assert np.all((seg[:, 0] >= 0) & (seg[:, 0] < 51)) and set(np.unique(seg[:, 3])) <= {1, 2}
        assert s.label is None and s.is_synthetic
    assert all(np.array_equal(views[0].extra["segments"], v.extra["segments"]) for v in views)
    assert [v.camera for v in views] == [1, 2, 3] and not np.allclose(views[0].data, views[1].data)
    # the second person appears only around interaction instances
    for i in range(len(ds)):
        s = ds[i]
        present = np.any(s.data[1] != 0, axis=(1, 2))
        inter = s.extra["segments"][np.isin(s.extra["segments"][:, 0], range(41, 51))]
        inside = np.zeros(s.n_frames, bool)
        for _, a, b, _ in inter:
            inside[a - 80:b] = True
        assert not np.any(present & ~inside)
        assert all(present[a:b].all() for _, a, b, _ in inter)


# -- speed -----------------------------------------------------------------------------------------------

def test_generation_speed():
    """Per-sample time of NTU-like 100-frame skeletons (report: `pytest -s` prints it)."""
    ds = preset("ntu120", n_frames=100, length_jitter=0.0)
    ds[0]
    n = 200
    t = time.perf_counter()
    for i in range(1, n + 1):
        ds[i * 571]
    ms = (time.perf_counter() - t) / n * 1e3
    imu = preset("utd_mhad")
    t = time.perf_counter()
    for i in range(50):
        imu[i]
    ms_pair = (time.perf_counter() - t) / 50 * 1e3
    print(f"\nsynthetic skeleton (2 x 100 x 25 x 3): {ms:.2f} ms/sample; UTD-like skeleton+IMU pair: {ms_pair:.2f} ms")
    assert ms < 20.0 and ms_pair < 60.0  # generous: the target is < 2 ms on an idle core


def test_simitate_sequence_is_synthetic_and_runs_through_the_metrics():
    from thesis_lib.data.synthetic import simitate_sequence
    from thesis_lib.metrics import trajectory as M

    a, b = simitate_sequence("heart", seed=1), simitate_sequence("heart", seed=1)
    assert a.hand.is_synthetic and a.estimate.is_synthetic
    np.testing.assert_array_equal(a.estimate.data, b.estimate.data)
    assert not np.array_equal(a.estimate.data, simitate_sequence("heart", seed=2).estimate.data)
    gt = M.Trajectory(a.hand.extra["stamps"], M.se3_from_pq(a.hand.data[:, :3], a.hand.data[:, 3:]))
    stamps = a.estimate.extra["stamps"]
    assert gt.stamps[0] <= stamps[0] and stamps[-1] <= gt.stamps[-1]
    # keypoint noise is 2 cm, outliers lie further along the viewing ray: the median error is small
    hand_at_kp = np.column_stack([np.interp(stamps, gt.stamps, gt.poses[:, k, 3]) for k in range(3)])
    err = np.linalg.norm(a.estimate.data - hand_at_kp, axis=1)
    assert 0.01 < np.median(err) < 0.06 and err.max() > 0.2
