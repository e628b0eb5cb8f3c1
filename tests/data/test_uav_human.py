import numpy as np
import pytest

from thesis_lib.data.errors import DatasetFormatError
from thesis_lib.data.uav_human import CSV1_TRAIN_SUBJECTS, load_uav_human, parse_name, read_skeleton

NAME = "P012S01G10B10H10UC022000LC021000A104R1_08241716"


def _write(path, frames, seed=0):
    """NTU-style text: frame count; per frame body count; per body info line, joint count, joints."""
    rng = np.random.default_rng(seed)
    out, truth = [str(len(frames))], {}
    for t, n_bodies in enumerate(frames):
        out.append(str(n_bodies))
        for m in range(n_bodies):
            out.append(f"{72057594037931648 + m} 0 0 0 0 0 0 0.1 0.2 2")
            out.append("17")
            joints = rng.random((17, 3)).round(5)
            truth[(t, m)] = joints
            out += [f"{x} {y} {z} 0.5 0.5" for x, y, z in joints]
    path.write_text("\r\n".join(out) + "\r\n")
    return truth


def test_reads_ntu_style_text_with_17_joints(tmp_path):
    p = tmp_path / f"{NAME}.txt"
    truth = _write(p, [1, 2, 0, 1])
    s = read_skeleton(p)
    assert s.data.shape == (2, 4, 17, 3) and (s.label, s.subject, s.replication) == (104, 12, 1)
    np.testing.assert_allclose(s.data[1, 1], truth[(1, 1)], rtol=1e-5)
    np.testing.assert_allclose(s.data[0, 3], truth[(3, 0)], rtol=1e-5)
    assert np.all(s.data[:, 2] == 0)


def test_protocol_lists_and_bad_files(tmp_path):
    assert len(CSV1_TRAIN_SUBJECTS) == 89 and len(set(CSV1_TRAIN_SUBJECTS)) == 89 and max(CSV1_TRAIN_SUBJECTS) <= 118
    assert parse_name(NAME)["label"] == 104
    good = tmp_path / f"{NAME}.txt"
    _write(good, [1])
    lines = good.read_bytes().decode().split("\r\n")
    (tmp_path / "P001S01G10B10H10UC022000LC021000A000R0_1.txt").write_text("\r\n".join(lines[:10]))  # truncated
    with pytest.raises(DatasetFormatError, match="file ends"):
        load_uav_human(tmp_path)
    res = load_uav_human(tmp_path, on_error="skip")
    assert len(res.samples) == 1 and len(res.skipped) == 1
