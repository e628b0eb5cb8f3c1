import json

import numpy as np
import pytest

from thesis_lib.data.errors import DatasetFormatError
from thesis_lib.data.toyota_smarthome import ACTIVITIES, load_toyota_smarthome, read_pose_json

NAME = "Drink.Fromcup_p03_r00_v05_c03_pose3d.json"


def _person(rng, score):
    return {"pose2d": rng.random(26).round(4).tolist(), "pose3d": rng.random(39).round(4).tolist(), "cumscore": score}


def test_reads_lcrnet_json_axis_major(tmp_path):
    rng = np.random.default_rng(0)
    frames = [[_person(rng, 1.0), _person(rng, 3.0)], [], [_person(rng, 2.0)]]
    (tmp_path / NAME).write_text(json.dumps({"njts": 13, "frames": frames}))
    s = read_pose_json(tmp_path / NAME)
    assert s.data.shape == (1, 3, 13, 3) and len(ACTIVITIES) == 31
    assert s.label == ACTIVITIES.index("Drink.Fromcup") and s.subject == 3 and s.camera == 3
    best = np.array(frames[0][1]["pose3d"])  # higher cumscore wins
    np.testing.assert_allclose(s.data[0, 0, :, 0], best[:13], rtol=1e-6)
    np.testing.assert_allclose(s.data[0, 0, :, 2], best[26:], rtol=1e-6)
    assert np.all(s.data[0, 1] == 0)


def test_bad_clip_raises_and_is_skipped(tmp_path):
    rng = np.random.default_rng(1)
    (tmp_path / NAME).write_text(json.dumps({"njts": 13, "frames": [[_person(rng, 1.0)]]}))
    bad = {"njts": 13, "frames": [[{"pose3d": [0.0] * 5, "cumscore": 1}]]}
    (tmp_path / "Walk_p02_r00_v01_c01_pose3d.json").write_text(json.dumps(bad))
    with pytest.raises(DatasetFormatError, match="pose3d"):
        load_toyota_smarthome(tmp_path)
    res = load_toyota_smarthome(tmp_path, on_error="skip")
    assert len(res.samples) == 1 and len(res.skipped) == 1
