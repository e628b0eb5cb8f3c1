"""``python -m thesis_lib evaluate trajectory``: JSON statistics on a real sequence, exit 2 on bad input."""

import json

import pytest

from thesis_lib.__main__ import main
from thesis_lib.data import simitate as S
from thesis_lib.metrics import trajectory as M


def test_evaluate_trajectory_real(real_dataset, capsys):
    ex = real_dataset("simitate") / "examples"
    csv, pkl = ex / "heart_2018-08-23-18-02-06.csv", ex / "heart_2018-08-23-18-02-06.pkl"
    assert main(["evaluate", "trajectory", "--gt", str(csv), "--est", str(pkl), "--align", "se3",
                 "--max-dt", "0.02"]) == 0
    out = json.loads(capsys.readouterr().out)
    seq = S.load_sequence(csv)
    gt = M.Trajectory.from_positions(seq.hand.extra["stamps"], seq.hand.data[:, :3], seq.hand.data[:, 3:])
    est = M.Trajectory.from_positions(seq.estimate.extra["stamps"], seq.estimate.data)
    expected = M.evaluate(gt, est, alignment="se3", max_dt=0.02)
    assert out["settings"]["n_associated"] == expected["settings"]["n_associated"] == 190
    for metric in ("ape", "rpe"):
        assert out[metric]["translation"]["rmse"] == pytest.approx(expected[metric]["translation"]["rmse"], abs=1e-12)


def test_evaluate_trajectory_bad_input_exits_2(tmp_path, capsys):
    bad = tmp_path / "bad.csv"
    bad.write_text("not,a,tf,dump\n")
    assert main(["evaluate", "trajectory", "--gt", str(bad), "--est", str(bad)]) == 2
    assert "not a /tf dump" in json.loads(capsys.readouterr().err)["error"]
