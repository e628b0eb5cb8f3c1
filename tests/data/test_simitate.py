"""Simitate readers: known values from the five real example files, malformed variants, and the
category/class/person/sequence layout on a fixture tree."""

import pickle

import numpy as np
import pytest

from thesis_lib.data import simitate as S
from thesis_lib.data.errors import DatasetFormatError

HEADER = ",".join(S.TF_HEADER)
# counts from the data's SOURCE.md (circle)
CIRCLE_PAIRS = {"world->hand": 805, "world->checkerboard": 805, "world->kinect2_mocap": 805,
                "kinect2_link->kinect2_rgb_optical_frame": 651,
                "kinect2_rgb_optical_frame->kinect2_ir_optical_frame": 651,
                "kinect2_mocap->kinect2_link": 56}
PKL_SHAPES = {"circle": 152, "heart": 191, "rect": 201, "triangle": 170, "zickzack": 185}


def tf_row(stamp, parent, child, xyz=(0, 0, 0), q=(0, 0, 0, 1)):
    return ",".join(map(str, [stamp, 0, stamp, parent, child, *xyz, *q]))


def write_tf(path, rows):
    path.write_text(HEADER + "\n" + "\n".join(rows) + "\n")
    return path


def minimal_tf(path, n=20, with_hand=True):
    rows = []
    for i in range(n):
        s = 1_500_000_000_000_000_000 + i * 8_333_333
        if with_hand:
            rows.append(tf_row(s, "world", "hand", (0.01 * i, 0, 1)))
        rows.append(tf_row(s, "world", "kinect2_mocap", (0, -1, 1.3)))
        rows.append(tf_row(s, "/kinect2_mocap", "/kinect2_link", (0.1, 0, 0)))
        rows.append(tf_row(s, "kinect2_link", "kinect2_rgb_optical_frame"))
    return write_tf(path, rows)


@pytest.fixture(scope="module")
def examples(real_dataset):
    return real_dataset("simitate") / "examples"


def test_real_circle_frame_pairs(examples):
    tf = S.read_tf_csv(examples / "circle_2018-08-23-17-55-04.csv")
    assert {k: v.n_frames for k, v in tf.items()} == CIRCLE_PAIRS
    hand = tf["world->hand"]
    assert hand.channel_names == S.POSE_CHANNELS and hand.axes == ("frame", "channel")
    # first hand row of the file, stamp from the header (ns -> s)
    np.testing.assert_allclose(hand.data[0, :3], [-0.326380550861, -0.164203584194, 1.18938851357])
    assert hand.extra["stamps_ns"][0] == 1535039704750603927
    assert hand.extra["stamps"][0] == pytest.approx(1535039704.750603927, abs=1e-6)
    assert hand.rate_hz == pytest.approx(120.0, abs=0.2)
    assert np.all(np.diff(hand.extra["stamps"]) > 0)
    np.testing.assert_allclose(np.linalg.norm(hand.data[:, 3:], axis=1), 1.0, atol=1e-12)


def test_real_examples_load_and_estimates_land_near_the_hand(examples):
    loaded = S.load_examples(examples)
    seqs, skipped = loaded.samples, loaded.skipped
    assert not skipped and [s.motion for s in seqs] == ["circle", "heart", "rect", "triangle", "zickzack"]
    for seq in seqs:
        assert seq.estimate.n_frames == PKL_SHAPES[seq.motion]
        assert 6.6 < seq.hand.extra["stamps"][-1] - seq.hand.extra["stamps"][0] < 6.9
        # the camera chain puts the keypoints in the world: the median distance to the
        # time-nearest hand pose is a few centimetres, as far as the raw keypoints are good
        hs = seq.hand.extra["stamps"]
        idx = np.clip(np.searchsorted(hs, seq.estimate.extra["stamps"]), 0, len(hs) - 1)
        d = np.linalg.norm(seq.estimate.data - seq.hand.data[idx, :3], axis=1)
        assert np.median(d) < 0.12, seq.name
        # and the optical centre sits near the mocap camera body
        body = S.static_transform(seq.tf["world->kinect2_mocap"])
        assert np.linalg.norm(seq.camera_pose[:3, 3] - body[:3, 3]) < 0.2


def test_the_recording_clock_is_kept_in_header_stamp_order(examples, tmp_path):
    # %time (column 0) is when the message was recorded, not the header stamp (column 2)
    tf = S.read_tf_csv(examples / "circle_2018-08-23-17-55-04.csv")
    hand = tf["world->hand"]
    assert hand.extra["receive_stamps_ns"][0] == 1535039704829299937  # the first hand row's %time
    lag = hand.extra["receive_stamps"] - hand.extra["stamps"]
    assert len(lag) == hand.n_frames and 0.078 < np.median(lag) < 0.079
    # rows out of header order: the recording times follow their rows, not the file order
    base = 1_500_000_000_000_000_000
    row = lambda stamp, recorded, x: ",".join(map(str, [recorded, 0, stamp, "world", "hand", x, 0, 1, 0, 0, 0, 1]))
    path = write_tf(tmp_path / "seq.csv", [row(base + 20, base + 95, 0.2), row(base, base + 90, 0.0), row(base + 10, base + 99, 0.1)])
    hand = S.read_tf_csv(path)["world->hand"]
    assert hand.extra["stamps_ns"].tolist() == [base, base + 10, base + 20]
    assert hand.extra["receive_stamps_ns"].tolist() == [base + 90, base + 99, base + 95]
    np.testing.assert_allclose(hand.data[:, 0], [0.0, 0.1, 0.2])


def test_camera_chain_composes_in_order(tmp_path):
    tf = S.read_tf_csv(minimal_tf(tmp_path / "seq.csv"))
    cam = S.camera_to_world(tf)
    np.testing.assert_allclose(cam[:3, 3], [0.1, -1, 1.3])
    with pytest.raises(DatasetFormatError, match="kinect2_ir_optical_frame"):
        S.camera_to_world(tf, optical_frame=S.IR_OPTICAL)


def test_csv_without_hand_frame_raises(tmp_path):
    path = minimal_tf(tmp_path / "nohand.csv", with_hand=False)
    with pytest.raises(DatasetFormatError, match="world->hand"):
        S.load_sequence(path)


@pytest.mark.parametrize("mutate, what", [
    (lambda t: "", "empty"),
    (lambda t: t.replace("%time", "time", 1), "header"),
    (lambda t: t.replace(",hand,", ",hand,abc,", 1), "fields"),
    (lambda t: t.replace(",0.0,0,1,", ",x,0,1,", 1), "non-numeric"),
    (lambda t: t.replace(",0,0,0,1\n", ",0,0,0,0\n", 1), "zero quaternion"),
])
def test_malformed_csv_variants(tmp_path, mutate, what):
    path = minimal_tf(tmp_path / "seq.csv")
    path.write_text(mutate(path.read_text()))
    with pytest.raises(DatasetFormatError, match=what):
        S.read_tf_csv(path)


def test_pickle_with_anything_but_arrays_is_refused(tmp_path):
    class Evil:
        def __reduce__(self):
            return (print, ("pwned",))

    bad = tmp_path / "evil.pkl"
    bad.write_bytes(pickle.dumps({"baseline_trajectory": Evil()}, protocol=0))
    with pytest.raises(DatasetFormatError, match="refusing"):
        S.read_baseline_pickle(bad)
    wrong = tmp_path / "wrong.pkl"
    wrong.write_bytes(pickle.dumps({"baseline_trajectory": np.zeros((5, 3))}, protocol=0))
    with pytest.raises(DatasetFormatError, match="N x 4"):
        S.read_baseline_pickle(wrong)
    nokey = tmp_path / "nokey.pkl"
    nokey.write_bytes(pickle.dumps({"other": np.zeros((5, 4))}, protocol=0))
    with pytest.raises(DatasetFormatError, match="baseline_trajectory"):
        S.read_baseline_pickle(nokey)


def test_good_protocol0_pickle_roundtrip(tmp_path):
    arr = np.column_stack([1.5e18 + np.arange(4) * 3.3e7, np.ones((4, 3))])
    path = tmp_path / "ok.pkl"
    path.write_bytes(pickle.dumps({"baseline_trajectory": arr}, protocol=0))
    s = S.read_baseline_pickle(path)
    np.testing.assert_array_equal(s.data, 1.0)
    assert s.extra["stamps"][1] - s.extra["stamps"][0] == pytest.approx(0.033, abs=1e-6)


def test_load_examples_skips_bad_files_and_keeps_good(tmp_path):
    minimal_tf(tmp_path / "circle_2018-01-01-00-00-00.csv")
    minimal_tf(tmp_path / "heart_2018-01-01-00-00-01.csv", with_hand=False)
    with pytest.raises(DatasetFormatError):
        S.load_examples(tmp_path)
    loaded = S.load_examples(tmp_path, on_error="skip")
    seqs, skipped = loaded.samples, loaded.skipped
    assert [s.motion for s in seqs] == ["circle"] and len(skipped) == 1
    assert seqs[0].label_name == "Circle" and seqs[0].estimate is None


def test_scan_dataset_layout_and_overview(tmp_path):
    root = tmp_path / "simitate"
    for person, n in (("raphael", 3), ("ivanna", 2)):
        for k in range(n):
            d = root / "basic_motions" / "circle" / person
            d.mkdir(parents=True, exist_ok=True)
            minimal_tf(d / f"circle_2018-01-01-00-00-0{k}.csv", n=13)  # 12 steps of 1/120 s
    folder = root / "motions" / "reach" / "raphael" / "reach_2018-01-01-00-00-00"
    folder.mkdir(parents=True)
    minimal_tf(folder / "tf.csv", n=25)
    (root / "motions" / "reach" / "raphael" / "notes.txt").write_text("ignored")
    bad = root / "motions" / "reach" / "ivanna"
    bad.mkdir(parents=True)
    minimal_tf(bad / "reach_x.csv", with_hand=False)

    with pytest.raises(DatasetFormatError):
        S.scan_dataset(root)
    records, skipped = S.scan_dataset(root, on_error="skip")
    assert len(records) == 6 and len(skipped) == 1
    overview = {(r["category"], r["class"]): r for r in S.sequence_overview(records)}
    circle = overview[("basic_motions", "circle")]
    assert circle["n_sequences"] == 5 and circle["n_persons"] == 2
    assert circle["avg_length_s"] == pytest.approx(12 * 8_333_333 / 1e9)
    assert circle["total_length_min"] == pytest.approx(5 * 12 * 8_333_333 / 1e9 / 60)
    assert overview[("motions", "reach")]["n_sequences"] == 1
