"""Who moves in a PKU-MMD instance (``pku_mmd_videos.instance_persons`` / ``person_statistics``):
hand-built skeletons with known motion, and the counts on the real cross-view test videos."""

from pathlib import Path

import numpy as np

from thesis_lib.data import pku_mmd_videos as pv
from thesis_lib.data.pku_mmd import PKULabels
from thesis_lib.data.sample import SKELETON_AXES, Sample


def _video(name, data, labels, starts, ends):
    lab = PKULabels(name, np.array(labels), np.array(starts, float), np.array(ends, float), np.ones(len(labels)), name)
    sample = Sample(data=data.astype(np.float32), axes=SKELETON_AXES, modality="skeleton", dataset="pku_mmd",
                    layout="ntu25")
    return pv.Video(name, Path(name), lab), sample


def _two_people(t=40):
    """Frames 0-19: both present, the second walks, the first stands (offset 1 m);
    frames 20-39: the second is absent, the first moves a little."""
    x = np.zeros((2, t, 25, 3))
    x[0] = 1.0
    x[0, 20:, :, 0] += np.linspace(0, 0.5, t - 20)[:, None]
    x[1, :20] = 2.0
    x[1, :20, :, 1] += np.linspace(0, 3, 20)[:, None]
    return x


def test_instance_persons_finds_the_moving_second_skeleton_and_ignores_an_absent_one():
    video, sample = _video("0001-M", _two_people(), [11, 4], [0, 20], [19, 39])
    got = pv.instance_persons(video, sample)
    assert got == [{"label": 11, "second_present": True, "second_moves_more": True},
                   {"label": 4, "second_present": False, "second_moves_more": False}]


def test_a_skeleton_appearing_from_zeros_is_not_motion():
    x = np.zeros((2, 20, 25, 3))
    x[0, :, :, 0] = np.linspace(0, 0.2, 20)[:, None]  # the first person moves 0.2 m in all
    x[1, 5:] = 5.0  # the second appears at frame 5 (a 5 m jump from zeros) and stands still
    video, sample = _video("0002-M", x, [0], [0], [19])
    (got,) = pv.instance_persons(video, sample)
    assert got["second_present"] and not got["second_moves_more"]
    # under half of the frames: not counted as present
    assert not pv.instance_persons(video, sample, min_present=0.9)[0]["second_present"]


def test_person_statistics_rows_per_part_and_class():
    video, sample = _video("0001-M", _two_people(), [11, 4], [0, 20], [19, 39])
    prot = pv.VideoProtocol("cross_view", (), (video,), 0, 1, False)
    names = [f"class {i}" for i in range(51)]
    rows = pv.person_statistics(prot, {video.name: sample}, names)
    assert rows == [["train", "", "all classes", 0, 0, 0],
                    ["test", 5, "class 4", 1, 0, 0], ["test", 12, "class 11", 1, 1, 1],
                    ["test", "", "all classes", 2, 1, 1]]
    assert all(len(r) == len(pv.PERSON_HEADER) for r in rows)


def test_on_the_real_test_view_half_of_the_instances_have_a_more_active_second_skeleton(real_dataset, tmp_path):
    real_dataset("pku_mmd")
    prot = pv.subset_protocol("cross_view").restrict(0, None)
    samples = pv.load_skeletons(prot.test, tmp_path)
    *per_class, total = [r for r in pv.person_statistics(prot, samples) if r[0] == "test"]
    assert total[3:] == [566, 541, 271]
    # the eight two-person classes hold 550 of the 566 test instances
    assert sum(r[3] for r in per_class if r[3] >= 50) == 550
