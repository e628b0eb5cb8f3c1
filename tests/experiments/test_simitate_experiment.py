"""thesis_lib.experiments.simitate: Table 7.3 rows as specs, run on a short real sequence; Table 7.2 cells."""

from dataclasses import replace

import numpy as np
import pytest

pytest.importorskip("pybullet")

from thesis_lib.data import simitate as S
from thesis_lib.experiments import simitate as X
from thesis_lib.outputs import Outputs
from thesis_lib.thesis.tables import load_tables

THESIS = load_tables()


def test_the_thesis_rows_come_out_with_the_thesis_names():
    names = [f"{m}_2018-08-23-17-55-04" for m in ("circle", "rect", "triangle", "heart", "zickzack")]
    specs = X.row_specs(names, ["TIAGo", "Sawyer"], variants={"KP": (X.thesis_ik("KP"),), "GT": (X.thesis_ik("GT"),)})
    assert [s.row for s in specs] == list(THESIS["7.3"].row_names)
    assert all(s.thesis_row == s.row for s in specs)


def test_both_ik_mechanisms_give_gt_rows_where_imitation_offers_them(monkeypatch):
    monkeypatch.setattr(X, "available_ik_mechanisms", lambda: X.IK_MECHANISMS)
    specs = X.row_specs(["heart_2018-08-23-18-02-06"], ["TIAGo", "Panda"])
    assert [(s.row, s.input, s.ik) for s in specs] == [
        ("Heart, TIAGo KP", "KP", "converged"), ("Heart, TIAGo GT", "GT", "single_call"),
        ("Heart, TIAGo GT (IK to convergence)", "GT", "converged"),
        ("Heart, Panda KP", "KP", "converged"), ("Heart, Panda GT", "GT", "single_call"),
        ("Heart, Panda GT (IK to convergence)", "GT", "converged")]
    assert specs[4].thesis_row == "Heart, Sawyer GT"  # the stand-in is compared with the Sawyer row


def test_without_single_call_the_converged_rows_carry_the_thesis_names(monkeypatch):
    monkeypatch.setattr(X, "available_ik_mechanisms", lambda: ("converged",))
    specs = X.row_specs(["circle_2018-08-23-17-55-04"], ["TIAGo"])
    assert [(s.row, s.ik) for s in specs] == [("Circle, TIAGo KP", "converged"), ("Circle, TIAGo GT", "converged")]
    with pytest.raises(ValueError, match="single_call"):
        X.row_specs(["circle_x"], ["TIAGo"], variants={"GT": ("single_call",)})


def test_a_spec_refuses_unknown_inputs_and_mechanisms():
    with pytest.raises(ValueError, match="input"):
        X.ImitationSpec("7.3", "r", "s", "TIAGo", "XX", "converged")
    with pytest.raises(ValueError, match="ik"):
        X.ImitationSpec("7.3", "r", "s", "TIAGo", "GT", "twice")


def _crop(sample, seconds):
    st = sample.extra["stamps"]
    keep = st <= st[0] + seconds
    extra = {k: v[keep] for k, v in sample.extra.items() if k in ("stamps", "stamps_ns", "receive_stamps", "receive_stamps_ns")}
    return sample.with_data(sample.data[keep], extra={**sample.extra, **extra})


def test_run_on_a_short_real_sequence_gives_result_cells_in_metres(real_dataset, tmp_path):
    from thesis_lib.sim import robots as R

    seqs, skipped, source = X.load_sequences(real_dataset("simitate"), motions=["heart"], require_real=True)
    assert source == "real" and not skipped and len(seqs) == 1
    seq = seqs[0]
    short = replace(seq, hand=_crop(seq.hand, 0.8), estimate=_crop(seq.estimate, 0.8))
    specs = X.row_specs([short.name], ["Panda"])
    outcomes = X.execute(specs, [short], [R.panda_spec()], X.ImitationConfig(iterations=10))
    cells = X.cells(outcomes, source)
    assert len(cells) == 4 * len(specs)
    assert {(c.table, c.kind, c.unit, c.source) for c in cells} == {("7.3", "result", "m", "real")}
    by = {(c.row, c.column): c.value for c in cells}
    for spec in specs:
        lo, mean, hi = by[(spec.row, "Min")], by[(spec.row, "Mean")], by[(spec.row, "Max")]
        assert 0 <= lo <= mean <= hi <= by[(spec.row, "RMSE")] * 10
    gt = [s for s in specs if s.input == "GT"]
    # from the ground truth itself, well inside the Panda's reach: the error is the IK's, mm or less
    assert all(by[(s.row, "Mean")] < 2e-3 for s in gt)
    kp = next(s for s in specs if s.input == "KP")
    assert by[(kp.row, "Mean")] > 10 * max(by[(s.row, "Mean")] for s in gt)  # keypoints are cm off
    if len(gt) == 2:  # both mechanisms: iterating IK to convergence cannot do worse than one call
        single, converged = (next(o for o in outcomes if o.spec.input == "GT" and o.spec.ik == ik)
                             for ik in ("single_call", "converged"))
        assert np.median(converged.result["imitation"].residuals) <= np.median(single.result["imitation"].residuals)
    Outputs("06_test", "smoke", base=tmp_path).cells(cells)  # units agree with the thesis table
    header, rows = X.thesis_comparison(outcomes, THESIS["7.3"])
    row = dict(zip(header, rows[0]))
    assert row["thesis row"] == "Heart, Sawyer KP" and row["thesis Mean"] == THESIS["7.3"].cell("Heart, Sawyer KP", "Mean")
    assert [r[0] for r in X.alignment_table(outcomes)[1]] == [s.row for s in specs]
    residuals = dict(zip(X.residual_table(outcomes)[0], X.residual_table(outcomes)[1][0]))
    assert residuals["steps"] == short.estimate.n_frames


def test_require_real_names_the_missing_folder(tmp_path):
    with pytest.raises(FileNotFoundError, match=str(tmp_path / "examples")):
        X.load_sequences(tmp_path, require_real=True)
    seqs, _, source = X.load_sequences(tmp_path, seed=0)
    assert source == "synthetic" and [s.motion for s in seqs] == ["circle", "heart"]


def test_table_7_2_from_the_examples_is_the_average_length_only(real_dataset):
    records, _, full = X.sequence_records(real_dataset("simitate"))
    assert not full and sorted(r.label for r in records) == sorted(S.BASIC_MOTIONS)
    cells = X.overview_cells(records, full, THESIS["7.2"].row_names)
    assert {c.column for c in cells} == {"Avg. Length in s"} and {c.kind for c in cells} == {"count"}
    assert "Zickzack" in {c.row for c in cells}  # the thesis spells it so in Table 7.2
    circle = next(c for c in cells if c.row == "Circle")
    csv_path = next(r.csv for r in records if r.label == "Circle")
    assert circle.value == pytest.approx(S.csv_duration(csv_path)) and circle.unit == "s"


def test_table_7_2_from_a_full_tree_has_every_column(tmp_path):
    recs = [S.SequenceRecord("Basic Motions", "Circle", f"p{i % 2}", f"s{i}", tmp_path / f"s{i}.csv", 6.0 + i)
            for i in range(3)] + [S.SequenceRecord("X", "Not a thesis class", "p", "s", tmp_path / "s.csv", 1.0)]
    cells = {(c.row, c.column): c for c in X.overview_cells(recs, True, THESIS["7.2"].row_names)}
    assert set(cells) == {("Circle", "# Seq"), ("Circle", "Avg. Length in s"), ("Circle", "Total Length in m")}
    assert cells[("Circle", "# Seq")].value == 3 and cells[("Circle", "# Seq")].unit == "count"
    assert cells[("Circle", "Avg. Length in s")].value == pytest.approx(7.0)
    assert cells[("Circle", "Total Length in m")].value == pytest.approx(21.0 / 60) and \
        cells[("Circle", "Total Length in m")].unit == "min"


def test_the_clock_table_scores_the_same_end_effector_on_the_hand_s_recording_clock():
    """A hand moving 0.5 m/s along x, recorded 80 ms after its header stamps, and a robot that is
    exactly at the hand at every header stamp: 0 m on the header clock, 0.5 x 0.08 = 0.04 m on the
    recording clock (each end-effector stamp meets the pose of 8 frames, 80 ms, earlier)."""
    from thesis_lib.metrics.trajectory import Trajectory, evaluate
    from thesis_lib.sim.imitation import Imitation

    n, dt, lag = 200, 0.01, 0.08
    stamps_ns = 1_535_000_000_000_000_000 + np.arange(n) * 10_000_000
    t = np.arange(n) * dt
    pose = np.column_stack([0.5 * t, np.zeros(n), np.ones(n), np.zeros((n, 3)), np.ones(n)])
    received_ns = stamps_ns + 80_000_000
    hand = S.trajectory_sample("test", "world->hand", stamps_ns, pose, receive_stamps=received_ns / 1e9,
                               receive_stamps_ns=received_ns)
    seq = S.SimitateSequence("heart_2018-08-23-18-02-06", "heart", hand, None, np.eye(4), {"world->hand": hand})
    stamps = hand.extra["stamps"]
    im = Imitation(stamps, pose[:, :3], pose[:, :3], np.zeros(n), np.ones(n, int), np.zeros(n, bool), np.zeros((n, 1)))
    gt = Trajectory.from_positions(stamps, pose[:, :3], name="hand")
    ape = {"none": evaluate(gt, Trajectory.from_positions(stamps, pose[:, :3], name="ee"), alignment="none", max_dt=0.02)}
    outcomes = [X.Outcome(spec, seq, {"imitation": im, "ape": ape}, None)
                for spec in X.row_specs([seq.name], ["TIAGo"], variants={"KP": ("converged",), "GT": ("single_call", "converged")})]
    header, rows = X.clock_table(outcomes, THESIS["7.3"])
    # only the thesis-named rows: KP (converged) and GT (one IK call per frame)
    assert [r[0] for r in rows] == ["Heart, TIAGo KP", "Heart, TIAGo GT"]
    row = dict(zip(header, rows[1]))
    assert row["clock offset s"] == pytest.approx(lag)
    assert row["Mean"] == pytest.approx(0.0, abs=1e-12)
    # every pose 8 frames back is 0.04 m away; the first stamps meet the first recorded pose within
    # max_dt, a little nearer
    assert row["Max (recorded)"] == pytest.approx(0.5 * lag)
    assert row["Mean (recorded)"] == pytest.approx(0.5 * lag, rel=0.01) and row["RMSE (recorded)"] == pytest.approx(0.5 * lag, rel=0.01)
    assert row["thesis row"] == "Heart, TIAGo GT" and row["thesis Mean"] == THESIS["7.3"].cell("Heart, TIAGo GT", "Mean")
    # the summary of both clocks over the two rows: |0 - thesis| on the header clock
    gaps = X.clock_gaps(header, rows)
    thesis_means = [THESIS["7.3"].cell(f"Heart, TIAGo {i}", "Mean") for i in ("KP", "GT")]
    assert gaps["header"] == (pytest.approx(sum(thesis_means) / 2), 2) and gaps["recording"][1] == 2
    # a hand without a recording clock (the synthetic stand-in) keeps its row, with None there
    bare = S.trajectory_sample("test", "world->hand", stamps_ns, pose)
    seq2 = replace(seq, hand=bare)
    header, rows = X.clock_table([replace(o, sequence=seq2) for o in outcomes], THESIS["7.3"])
    row = dict(zip(header, rows[1]))
    assert row["clock offset s"] is None and row["Mean (recorded)"] is None and row["Mean"] == pytest.approx(0.0, abs=1e-12)
    assert set(X.clock_gaps(header, rows)) == {"header"}
