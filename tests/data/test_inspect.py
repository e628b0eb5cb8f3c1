"""``python -m thesis_lib inspect PATH`` on real files and on a malformed one (subprocess)."""

import json
import subprocess
import sys

import pytest

from thesis_lib.config import REPO_ROOT


def inspect(path):
    return subprocess.run([sys.executable, "-m", "thesis_lib", "inspect", str(path)], cwd=REPO_ROOT,
                          capture_output=True, text=True, timeout=60)


def run_ok(path) -> dict:
    proc = inspect(path)
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout)


def test_ntu_skeleton(real_dataset):
    info = run_ok(real_dataset("ntu_rgbd") / "skeletons" / "S001C001P001R001A011.skeleton")
    assert info["format"] == "ntu_skeleton"
    assert (info["frames"], info["bodies"], info["persons"], info["joints"]) == (82, 1, 2, 25)
    assert (info["label"], info["label_name"], info["subject"], info["setup"], info["camera"], info["trial"]) == (
        10, "reading", 1, 1, 1, 1)


def test_utd_mat_files(real_dataset):
    root = real_dataset("utd_mhad")
    skel = run_ok(root / "Skeleton" / "a1_s1_t1_skeleton.mat")
    assert (skel["format"], skel["frames"], skel["joints"], skel["persons"]) == ("utd_mhad_skeleton", 48, 20, 1)
    iner = run_ok(root / "Inertial" / "a27_s8_t3_inertial.mat")
    assert (iner["format"], iner["channels"], iner["label"], iner["subject"], iner["trial"]) == (
        "utd_mhad_inertial", 6, 26, 8, 3)


def test_pku_files(real_dataset):
    root = real_dataset("pku_mmd")
    skel = run_ok(root / "PKU_Skeleton_Renew" / "0036-M.txt")
    assert (skel["format"], skel["frames"], skel["persons"], skel["joints"], skel["camera"]) == (
        "pku_mmd_skeleton", 1258, 2, 25, 2)
    labels = run_ok(root / "Train_Label_PKU_final" / "0036-M.txt")
    assert (labels["format"], labels["instances"]) == ("pku_mmd_labels", 7)
    split = run_ok(root / "Split" / "cross-subject.txt")
    assert (split["train_videos"], split["test_videos"]) == (944, 132)


def test_ts(real_dataset):
    info = run_ok(real_dataset("basic_motions") / "BasicMotions_TEST.ts")
    assert (info["format"], info["cases"], info["frames"], info["channels"]) == ("uea_ts", 40, 100, 6)
    assert info["class_counts"] == {"Standing": 10, "Running": 10, "Walking": 10, "Badminton": 10}


def test_malformed_exits_2_naming_the_file(real_dataset, tmp_path):
    src = real_dataset("ntu_rgbd") / "skeletons" / "S001C001P001R001A011.skeleton"
    bad = tmp_path / src.name
    bad.write_bytes(src.read_bytes()[:50_000])  # cut mid-frame
    proc = inspect(bad)
    assert proc.returncode == 2 and proc.stdout == ""
    assert "DatasetFormatError" in proc.stderr and str(bad) in proc.stderr and "truncated" in proc.stderr


@pytest.mark.parametrize("name,content", [("x.csv", b"1,2\n"), ("missing.skeleton", None)])
def test_unknown_or_absent_file(tmp_path, name, content):
    path = tmp_path / name
    if content is not None:
        path.write_bytes(content)
    proc = inspect(path)
    assert proc.returncode == 2 and str(path) in proc.stderr
