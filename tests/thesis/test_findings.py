"""thesis_lib.thesis.findings: the thesis's orderings of cells, on its numbers and on ours."""

from __future__ import annotations

import csv

import pytest

from thesis_lib.experiments.base import Cell
from thesis_lib.outputs import Outputs
from thesis_lib.thesis import findings as F
from thesis_lib.thesis.compare import compare, read_regenerated
from thesis_lib.thesis.tables import load_tables

PROFILE = "smoke"
PVA = F.Finding("pva", "§6.4.3", "pva best", F._cells("6.3", F._VIDEO_63, "pva"), F._cells("6.3", F._VIDEO_63, "p", "v"))


@pytest.fixture(scope="module")
def thesis():
    return load_tables()


def test_every_finding_names_thesis_cells_and_holds_on_the_thesis_numbers(thesis):
    # A wrong row or column name, or a claim transcribed the wrong way round, fails here.
    assert len({f.id for f in F.FINDINGS}) == len(F.FINDINGS)
    for f in F.FINDINGS:
        assert f.higher and f.lower, f.id
        for ref in f.higher + f.lower:
            assert thesis[ref.table].has_cell(ref.row, ref.column), (f.id, ref)
        c = F.check(f, thesis, {})
        assert c.thesis_gap is not None and c.thesis_gap > 0, f.id
        assert c.gap is None and _here(c) == "not regenerated"


def _here(c):
    """The check's regenerated verdict, as the table shows it."""
    return c.row()[F.HEADER.index("here")]


def _results(tmp_path, values, source="real", std=None, seeds=1, epochs=None):
    out = Outputs("05_test", PROFILE, base=tmp_path)
    out.cells([Cell("6.3", row, F._VIDEO_63, v, "result", "%", source, std=std, seeds=seeds) for row, v in values.items()])
    if epochs is not None:
        out.table("6_runs", ["table", "row", "epochs"], [["6.3", r, e] for r, e in epochs.items()], source=source,
                  caption="runs")
    root = tmp_path / PROFILE
    return root, read_regenerated(root)


def test_holds_does_not_hold_and_the_gap(tmp_path, thesis):
    _, cells = _results(tmp_path, {"pva": 50.0, "p": 40.0, "v": 45.0})
    (c,) = F.check_all(thesis, cells, findings=[PVA])
    assert c.gap == pytest.approx(5.0) and _here(c) == "holds" and c.sources == ("real",)
    assert c.thesis_gap == pytest.approx(77.0 - 58.0)
    _, cells = _results(tmp_path / "b", {"pva": 44.0, "p": 40.0, "v": 45.0})
    (c,) = F.check_all(thesis, cells, findings=[PVA])
    assert c.gap == pytest.approx(-1.0) and _here(c) == "does not hold" and not c.notes


def test_unequal_epochs_synthetic_data_and_seed_spread_are_flagged(tmp_path, thesis):
    root, cells = _results(tmp_path, {"pva": 50.0, "p": 40.0, "v": 45.0}, epochs={"pva": 24, "p": 6, "v": 6})
    budgets = F.epoch_budgets(root / "tables")
    assert budgets[("05_test", "6.3", "pva")] == 24
    (c,) = F.check_all(thesis, cells, budgets, findings=[PVA])
    assert c.notes == ("unequal training: 24 epochs pva; 6 epochs p, v",)
    root, cells = _results(tmp_path / "b", {"pva": 50.0, "p": 40.0, "v": 45.0}, epochs={"pva": 6, "p": 6, "v": 6})
    (c,) = F.check_all(thesis, cells, F.epoch_budgets(root / "tables"), findings=[PVA])
    assert c.notes == ()
    _, cells = _results(tmp_path / "c", {"pva": 50.0, "p": 40.0, "v": 45.0}, source="synthetic", std=4.0, seeds=3)
    (c,) = F.check_all(thesis, cells, findings=[PVA])
    assert "synthetic cells: not a reproduction" in c.notes
    assert any("within the seeds' spread" in n for n in c.notes)  # 5 pp < hypot(4, 4)


def test_compare_writes_the_findings_and_removes_them_when_nothing_is_ordered(tmp_path):
    root, _ = _results(tmp_path, {"pva": 50.0, "p": 40.0, "v": 45.0, "a": 30.0, "A": 10.0, "pv": 44.0,
                                  "pvaA": 41.0})
    report = compare(PROFILE, base=tmp_path).read_text()
    assert "## The thesis's findings" in report
    with open(root / "tables" / "findings.csv", newline="") as f:
        lines = list(csv.reader(f))
    assert tuple(lines[0]) == F.HEADER and len(lines) == 1 + len(F.FINDINGS)
    by_id = {line[0]: line for line in lines[1:]}
    assert by_id["6-pva-best"][F.HEADER.index("here")] == "holds"
    assert float(by_id["6-derivatives"][F.HEADER.index("our gap")]) == -5  # p 40 - v 45
    assert by_id["6-derivatives"][F.HEADER.index("here")] == "does not hold"
    assert by_id["4-channel"][F.HEADER.index("here")] == "not regenerated"
    assert "tables/findings.md" not in report.split("## Other tables", 1)[1]
    (root / "regenerated" / "05_test.csv").unlink()
    report = compare(PROFILE, base=tmp_path).read_text()
    assert "## The thesis's findings" not in report and not (root / "tables" / "findings.csv").exists()
