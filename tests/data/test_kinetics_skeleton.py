import json

import numpy as np
import pytest

from thesis_lib.data.errors import DatasetFormatError
from thesis_lib.data.kinetics_skeleton import load_kinetics_skeleton, read_video_json


def _person(rng, score):
    return {"pose": [round(float(v), 3) for v in rng.random(36)], "score": [score] * 18}


def _video(n_frames=4, label="abseiling", index=0, seed=0):
    rng = np.random.default_rng(seed)
    data = [{"frame_index": t + 1, "skeleton": [_person(rng, 0.2), _person(rng, 0.9), _person(rng, 0.5)]}
            for t in range(n_frames)]
    data[2]["skeleton"] = []  # a frame without detections, as in the release
    return {"data": data, "label": label, "label_index": index}


def test_reads_st_gcn_json_and_keeps_two_best_people(tmp_path):
    v = _video()
    (tmp_path / "vid.json").write_text(json.dumps(v))
    s = read_video_json(tmp_path / "vid.json")
    assert s.data.shape == (2, 4, 18, 3) and s.layout == "coco18" and s.label == 0 and s.label_name == "abseiling"
    best = v["data"][0]["skeleton"][1]  # the 0.9-score person ranks first
    np.testing.assert_allclose(s.data[0, 0, :, 0], best["pose"][0::2], rtol=1e-6)
    np.testing.assert_allclose(s.data[0, 0, :, 1], best["pose"][1::2], rtol=1e-6)
    np.testing.assert_allclose(s.data[1, 0, :, 2], 0.5)
    assert np.all(s.data[:, 2] == 0)


def test_folder_with_label_file(tmp_path):
    (tmp_path / "kinetics_val").mkdir()
    for i, vid in enumerate(["b", "a", "c"]):
        (tmp_path / "kinetics_val" / f"{vid}.json").write_text(json.dumps(_video(index=i, seed=i)))
    labels = {"a": {"has_skeleton": True, "label": "x", "label_index": 1},
              "b": {"has_skeleton": True, "label": "x", "label_index": 0},
              "c": {"has_skeleton": False, "label": "x", "label_index": 2}}
    (tmp_path / "kinetics_val_label.json").write_text(json.dumps(labels))
    res = load_kinetics_skeleton(tmp_path, "val")
    assert [s.name for s in res.samples] == ["a", "b"]


def test_bad_pose_length_raises(tmp_path):
    v = _video()
    v["data"][0]["skeleton"][0]["pose"] = [0.0] * 10
    (tmp_path / "bad.json").write_text(json.dumps(v))
    with pytest.raises(DatasetFormatError, match="skeleton"):
        read_video_json(tmp_path / "bad.json")
    (tmp_path / "trunc.json").write_text('{"data": [')
    with pytest.raises(DatasetFormatError):
        read_video_json(tmp_path / "trunc.json")
