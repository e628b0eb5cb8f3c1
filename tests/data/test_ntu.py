"""NTU RGB+D .skeleton reader, names and missing lists, on the real sample files."""

import numpy as np
import pytest

from thesis_lib.data import ntu
from thesis_lib.data.sample import SKELETON_AXES

FILES = {  # name: (frames, action id), from ntu_rgbd/SOURCE.md
    "S001C001P001R001A011": (82, 11),
    "S002C001P003R001A003": (100, 3),
    "S003C001P015R001A034": (71, 34),
}


@pytest.fixture(scope="module")
def ntu_dir(real_dataset):
    return real_dataset("ntu_rgbd")


@pytest.mark.parametrize("name", sorted(FILES))
def test_real_files_parse(ntu_dir, name):
    s = ntu.read_skeleton(ntu_dir / "skeletons" / f"{name}.skeleton")
    frames, action = FILES[name]
    assert s.axes == SKELETON_AXES and s.data.dtype == np.float32
    assert s.data.shape == (2, frames, 25, 3)
    assert s.extra["n_bodies"] == 1 and (s.extra["bodies_per_frame"] == 1).all()
    assert not s.data[1].any(), "second person slot of a one-body file must be zeros"
    assert np.abs(s.data[0]).sum(axis=(1, 2)).min() > 0, "the tracked body is present in every frame"
    meta = ntu.parse_sample_name(name)
    assert (s.label, s.subject, s.setup, s.camera, s.replication) == (
        action - 1, meta.subject, meta.setup, meta.camera, meta.replication)
    assert s.label_name == ntu.ACTION_NAMES[action - 1]
    assert s.layout == "ntu25" and s.dataset == "ntu60" and s.rate_hz == 30.0


def test_known_values(ntu_dir):
    path = ntu_dir / "skeletons" / "S001C001P001R001A011.skeleton"
    s = ntu.read_skeleton(path)
    assert s.extra["body_ids"] == ("72057594037931648",)
    # first joint line of the file: 0.2058097 0.1920515 3.810989 ...
    np.testing.assert_allclose(s.data[0, 0, 0], [0.2058097, 0.1920515, 3.810989], rtol=1e-6)
    assert path.read_bytes()[:4] == b"82\r\n"  # CRLF, as released


def test_name_parsing_and_action_names():
    n = ntu.parse_sample_name("S018C003P008R001A061.skeleton")
    assert n == (18, 3, 8, 1, 61) and n.label == 60 and n.dataset == "ntu120"
    assert str(n) == "S018C003P008R001A061"
    with pytest.raises(ValueError):
        ntu.parse_sample_name("S18C3P8R1A61")
    assert len(ntu.ACTION_NAMES) == 120
    assert ntu.action_name(1) == "drink water"
    assert ntu.action_name(60) == "walking apart from each other"
    assert ntu.action_name(61) == "put on headphone"
    assert ntu.action_name(120) == "finger-guessing game (playing rock-paper-scissors)"


def test_action_names_match_official_readme(ntu_dir):
    import re

    text = (ntu_dir / "official_lists" / "README.md").read_text(encoding="utf-8")
    listed = {int(a): n.strip().rstrip(".").strip() for a, n in re.findall(r"^\* A(\d+)\.\s*(.*)$", text, re.M)}
    assert listed == {a: ntu.action_name(a) for a in range(1, 121)}


def test_missing_lists(ntu_dir):
    m60, m120 = ntu.missing_skeletons("ntu60"), ntu.missing_skeletons("ntu120")
    assert len(m60) == 302 and len(m120) == 535 and m60 <= m120
    assert ntu.is_missing_skeleton("S001C002P005R002A008")
    assert ntu.is_missing_skeleton("/x/S001C002P005R002A008.skeleton")
    assert not any(ntu.is_missing_skeleton(n) for n in FILES)


def _body_lines(body_id, xyz):
    joints = "\r\n".join(" ".join(f"{v:.4f}" for v in (*p, 0, 0, 0, 0, 1, 0, 0, 0, 2)) for p in xyz)
    return f"{body_id} 0 1 1 1 1 0 0 0 2\r\n25\r\n{joints}\r\n"


def test_body_tracking_energy_and_zero_fill(tmp_path):
    """Two-body file built from a real body: tracking by bodyID across slot swaps, selection by
    motion energy, zero-fill where a body is absent, empty first frame kept, third body dropped."""
    rng = np.random.default_rng(0)
    still = rng.normal(size=(25, 3)) * 0.01  # a nearly static body (e.g. furniture)
    frames = []
    n = 6
    for t in range(n):
        mover = np.full((25, 3), 0.3 * t) + np.arange(25)[:, None] * 0.01  # a moving actor
        bodies = []
        if t == 0:
            pass  # first frame: no body
        elif t % 2:
            bodies = [("111", still), ("222", mover)]
        else:
            bodies = [("222", mover), ("333", still * 0.5)] if t == 4 else [("222", mover)]
        frames.append(f"{len(bodies)}\r\n" + "".join(_body_lines(b, x) for b, x in bodies))
    path = tmp_path / "S020C002P050R002A110.skeleton"
    path.write_bytes((f"{n}\r\n" + "".join(frames)).encode())
    s = ntu.read_skeleton(path)
    assert s.data.shape == (2, n, 25, 3)
    assert s.extra["n_bodies"] == 3 and s.extra["body_ids"] == ("222", "111")
    assert s.extra["motion_energy"][0] > s.extra["motion_energy"][1]
    assert not s.data[:, 0].any(), "the empty first frame stays (zeros)"
    np.testing.assert_allclose(s.data[0, 3, 0], [0.9, 0.9, 0.9], atol=1e-4)  # the actor, slot-swapped frame
    assert not s.data[1, 2].any() and not s.data[1, 4].any(), "body 111 absent in even frames -> zeros"
    np.testing.assert_allclose(s.data[1, 1], still, atol=1e-4)
    assert (s.setup, s.camera, s.subject, s.replication, s.label, s.dataset) == (20, 2, 50, 2, 109, "ntu120")


def test_folder_loader_excludes_missing(ntu_dir, tmp_path):
    import shutil

    for name in FILES:
        shutil.copy(ntu_dir / "skeletons" / f"{name}.skeleton", tmp_path)
    # a name from the missing list (content copied from a good file): must not be loaded
    shutil.copy(ntu_dir / "skeletons" / "S001C001P001R001A011.skeleton", tmp_path / "S001C002P005R002A008.skeleton")
    result = ntu.load_ntu_folder(tmp_path)
    assert [s.name for s in result] == sorted(FILES) and result.skipped == []
    assert len(ntu.load_ntu_folder(tmp_path, exclude_missing=False)) == 4


def test_parse_is_fast(ntu_dir):
    import time

    path = ntu_dir / "skeletons" / "S002C001P003R001A003.skeleton"
    t = time.perf_counter()
    for _ in range(10):
        ntu.read_skeleton(path)
    assert (time.perf_counter() - t) / 10 < 0.1, "a 100-frame file should parse in well under 100 ms"


def test_empty_leading_frames_are_kept(ntu_dir, tmp_path):
    """A real file whose first 5 frames are made body-less still loads; those frames are zeros."""
    src = ntu_dir / "skeletons" / "S003C001P015R001A034.skeleton"
    lines = src.read_bytes().split(b"\r\n")
    per_frame = 1 + 1 + 1 + 25  # body count, body info, joint count, 25 joints
    damaged = [lines[0]] + [b"0"] * 5 + lines[1 + 5 * per_frame:]
    path = tmp_path / src.name
    path.write_bytes(b"\r\n".join(damaged))
    original, s = ntu.read_skeleton(src), ntu.read_skeleton(path)
    assert s.data.shape == original.data.shape
    assert not s.data[:, :5].any()
    np.testing.assert_array_equal(s.data[:, 5:], original.data[:, 5:])
    assert list(s.extra["bodies_per_frame"][:6]) == [0, 0, 0, 0, 0, 1]
