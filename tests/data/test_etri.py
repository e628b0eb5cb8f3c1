import numpy as np
import pytest

from thesis_lib.data.errors import DatasetFormatError
from thesis_lib.data.etri import is_cross_subject_test, load_etri, parse_name, read_csv


def _header():
    cols = ["frameNum", "bodyindexID"]
    for k in range(1, 26):
        cols += [f"joint{k}_3dX", f"joint{k}_3dY", f"joint{k}_3dZ", f"joint{k}_depthX", f"joint{k}_depthY",
                 f"joint{k}_colorX", f"joint{k}_colorY", f"joint{k}_orientationW", f"joint{k}_orientationX",
                 f"joint{k}_orientationY", f"joint{k}_orientationZ", f"joint{k}_trackingState"]
    return cols


def _write(path, frames=3, bodies=(2,), seed=0):
    rng = np.random.default_rng(seed)
    header = _header()
    rows, xyz = [], {}
    for t in range(1, frames + 1):
        for b in bodies:
            vals = rng.random(len(header) - 2).round(4)
            rows.append([t, b, *vals])
            xyz[(t, b)] = vals.reshape(25, 12)[:, :3]
    path.write_text(",".join(header) + "\n" + "\n".join(",".join(str(v) for v in r) for r in rows) + "\n")
    return xyz


def test_reads_joint_columns_by_name(tmp_path):
    p = tmp_path / "A012_P006_G001_C003.csv"
    xyz = _write(p, bodies=(5, 2))
    s = read_csv(p)
    assert s.data.shape == (2, 3, 25, 3) and s.layout == "ntu25"
    assert (s.label, s.subject, s.setup, s.camera) == (11, 6, 1, 3)
    np.testing.assert_allclose(s.data[0, 1], xyz[(2, 5)], rtol=1e-6)  # first-seen body is person 0
    np.testing.assert_allclose(s.data[1, 2], xyz[(3, 2)], rtol=1e-6)
    assert is_cross_subject_test(s.subject) and not is_cross_subject_test(7)


def test_folder_and_bad_files(tmp_path):
    _write(tmp_path / "A001P001G001C001.csv")
    (tmp_path / "A002P001G001C001.csv").write_text("frameNum,bodyindexID,foo\n1,1,2\n")
    with pytest.raises(DatasetFormatError, match="header"):
        load_etri(tmp_path)
    res = load_etri(tmp_path, on_error="skip")
    assert len(res.samples) == 1 and len(res.skipped) == 1
    assert parse_name("A055_P100_G002_C008")["label"] == 54
