"""PKU-MMD skeleton, label, split and action-name readers, on the real files."""

import numpy as np
import pytest

from thesis_lib.data import pku_mmd
from thesis_lib.data.sample import SKELETON_AXES


@pytest.fixture(scope="module")
def pku(real_dataset):
    return real_dataset("pku_mmd")


@pytest.mark.parametrize("view,frames", [("L", 1261), ("M", 1258), ("R", 1307)])
def test_skeletons(pku, view, frames):
    s = pku_mmd.read_skeleton(pku / "PKU_Skeleton_Renew" / f"0036-{view}.txt")
    assert s.axes == SKELETON_AXES and s.data.shape == (2, frames, 25, 3) and s.data.dtype == np.float32
    assert s.camera == "LMR".index(view) + 1 and s.extra["video"] == 36 and s.layout == "ntu25"
    present = s.extra["person_present"]
    assert present.shape == (2, frames)
    assert np.array_equal(present, np.any(s.data != 0, axis=(2, 3)))
    assert not s.data[1][~present[1]].any()
    labels = pku_mmd.read_labels(pku / "Train_Label_PKU_final" / f"0036-{view}.txt")
    assert len(labels) == 7 and labels.end.max() <= frames


def test_skeleton_values_match_text(pku):
    path = pku / "PKU_Skeleton_Renew" / "0036-L.txt"
    first = np.array(path.read_text().splitlines()[0].split(), dtype=float)
    s = pku_mmd.read_skeleton(path)
    np.testing.assert_allclose(s.data[0, 0].ravel(), first[:75], rtol=1e-6)
    np.testing.assert_allclose(s.data[1, 0].ravel(), first[75:], rtol=1e-6)


def test_all_label_files(pku):
    result = pku_mmd.load_labels(pku / "Train_Label_PKU_final")
    assert len(result) == 1076 and result.skipped == []
    labels = np.concatenate([x.label for x in result])
    conf = np.concatenate([x.confidence for x in result])
    assert len(labels) == 21545
    assert np.array_equal(np.unique(labels), np.arange(51))  # zero-based 0..50
    assert dict(zip(*map(list, np.unique(conf, return_counts=True)))) == {0: 135, 1: 523, 2: 20887}
    first = pku_mmd.read_labels(pku / "Train_Label_PKU_final" / "0002-L.txt")
    assert (first.label[0] + 1, first.start[0], first.end[0], first.confidence[0]) == (32, 182, 235, 2)


def test_split_files(pku):
    for protocol, n_train, n_test in (("cross_view", 717, 359), ("cross_subject", 944, 132)):
        train, test = pku_mmd.read_split_file(pku / "Split" / pku_mmd.SPLIT_FILES[protocol])
        assert (len(train), len(test)) == (n_train, n_test)
        assert not set(train) & set(test) and len(set(train) | set(test)) == 1076
    train, test = pku_mmd.read_split_file(pku / "Split" / "cross-view.txt")
    assert all(v.endswith(("-L", "-R")) for v in train) and all(v.endswith("-M") for v in test)
    assert "0036-L" in pku_mmd.read_split_file(pku / "Split" / "cross-subject.txt")[0]


def test_split_file_parsing_is_robust(tmp_path):
    p = tmp_path / "split.txt"
    p.write_text("Training videos:\r\n0002-L, 0002-R,\r\n 0003-L\r\n\r\nValidation videos: \r\n0004-M, 0005-M\r\n")
    assert pku_mmd.read_split_file(p) == (("0002-L", "0002-R", "0003-L"), ("0004-M", "0005-M"))


def test_action_names(pku):
    names = pku_mmd.read_action_names(pku / "Split" / "Actions.xlsx")
    assert len(names) == 51 and names[0] == "bow" and names[1] == "brushing hair"
    assert pku_mmd.action_names() == names
