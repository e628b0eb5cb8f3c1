"""thesis_lib.thesis.compare: regenerated long-format cells beside the thesis tables."""

from __future__ import annotations

import csv
import re

import numpy as np
import pytest

from thesis_lib.__main__ import main
from thesis_lib.data.errors import DatasetFormatError
from thesis_lib.experiments.base import Cell
from thesis_lib.outputs import LONG_COLUMNS, Outputs
from thesis_lib.thesis.compare import (CELL_COLUMNS, STATUS_COUNTS, STATUS_COUNTS_SYNTHETIC, STATUS_NONE,
                                       STATUS_PARTLY_REAL, STATUS_PROPERTIES, STATUS_REAL, STATUS_SYNTHETIC,
                                       STATUS_UNKNOWN, compare)
from thesis_lib.thesis.tables import load_tables

PROFILE = "smoke"


@pytest.fixture
def results(tmp_path):
    """A results tree as two notebooks would leave it, and its comparison."""
    out = Outputs("02_test", PROFILE, base=tmp_path)
    out.cells([Cell("3.4", "Ours (Sparse, Skeleton, AIS)", "Accuracy", 91.25, "result", "%", "real", std=0.75, seeds=3),
               Cell("3.4", "Ours (Dense, Fused)", "Accuracy", 92.5, "result", "%", "real", seeds=3),
               Cell("3.4", "Ours (extra ablation)", "Accuracy", 50.0, "result", "%", "real", seeds=3),
               Cell("3.5", "Ours (Sparse)", "Accuracy", 40.0, "result", "%", "synthetic"),
               Cell("3.11", "Ours (Sparse)", "Bogus column", 1.0, "result", "%", "real"),
               Cell("9.9", "x", "y", 1.0, "result", "", "synthetic")])
    out.figure(np.zeros((4, 4, 3), dtype=np.uint8), "02_example", source="synthetic")
    other = Outputs("03_test", PROFILE, base=tmp_path)
    other.cells([Cell("3.6", "Ours (Sparse, Raw)", "Accuracy", 95.0, "result", "%", "real"),
                 Cell("3.6", "Ours (Sparse, Raw)", "mpcA", 80.0, "result", "%", "synthetic")])
    other.table("03_counts", ["a"], [[1]], source="real", caption="Counts")
    nb = tmp_path / PROFILE / "notebooks"
    nb.mkdir(parents=True)
    (nb / "02_test.ipynb").write_text("{}")
    report = compare(PROFILE, base=tmp_path)
    return tmp_path / PROFILE, report


def _csv(path):
    with open(path, newline="") as f:
        return list(csv.reader(f))


def _summary(report_text: str) -> dict[str, list[str]]:
    """Table id -> the cells of its line in REPORT.md's summary table."""
    section = report_text.split("## Thesis tables", 1)[1].split("## Warnings", 1)[0]
    rows = {}
    for line in section.splitlines():
        if line.startswith("| ") and not line.startswith("| Table"):
            cells = [c.strip() for c in line.strip("|").split(" | ")]
            rows[cells[0]] = cells
    return rows


def test_table_csv_has_one_line_per_cell_and_the_delta(results):
    root, _ = results
    rows = _csv(root / "tables" / "table_3.4.csv")
    assert tuple(rows[0]) == CELL_COLUMNS == ("row", "column", "thesis", "regenerated", "std", "delta", "kind", "unit",
                                              "source", "seeds")
    body = {(r[0], r[1]): r for r in rows[1:]}
    # 18 thesis rows x 1 column, plus the extra regenerated row
    assert len(rows) - 1 == 19
    r = dict(zip(CELL_COLUMNS, body[("Ours (Sparse, Skeleton, AIS)", "Accuracy")]))
    assert float(r["thesis"]) == 93.3 and float(r["regenerated"]) == 91.25 and float(r["std"]) == 0.75
    assert float(r["delta"]) == pytest.approx(91.25 - 93.3)
    assert (r["kind"], r["unit"], r["source"], r["seeds"]) == ("result", "%", "real", "3")
    r = dict(zip(CELL_COLUMNS, body[("Ours (Dense, Fused)", "Accuracy")]))
    assert float(r["delta"]) == pytest.approx(92.5 - 91.5) and r["std"] == ""
    # a thesis cell nobody regenerated: thesis value only
    r = dict(zip(CELL_COLUMNS, body[("Zhao et al. [Zha+19b]", "Accuracy")]))
    assert (r["thesis"], r["regenerated"], r["delta"], r["source"]) == ("92.8", "", "", "")
    # the extra ablation row: no thesis value, no delta
    r = dict(zip(CELL_COLUMNS, body[("Ours (extra ablation)", "Accuracy")]))
    assert (r["thesis"], r["regenerated"], r["delta"]) == ("", "50", "")


def test_markdown_twin_states_provenance_and_warns_on_synthetic(results):
    root, _ = results
    real = (root / "tables" / "table_3.4.md").read_text()
    synthetic = (root / "tables" / "table_3.5.md").read_text()
    for md in (real, synthetic):
        assert "Profile `smoke`" in md and "revision" in md and "02_test" in md
    assert "data: real" in real and "**Warning" not in real
    assert "data: synthetic" in synthetic
    assert re.search(r"\*\*Warning: .*synthetic.*not comparable.*\*\*", synthetic)
    line = next(l for l in synthetic.splitlines() if l.startswith("| Ours (Sparse) |"))
    assert "not comparable" in line and "-51.2" in line


def test_report_lists_every_thesis_table_with_its_status(results):
    root, report = results
    assert report == root / "REPORT.md"
    summary = _summary(report.read_text())
    tables = load_tables()
    expected = {tid: STATUS_NONE for tid in tables}
    expected.update({"3.4": STATUS_REAL, "3.11": STATUS_REAL, "3.5": STATUS_SYNTHETIC, "3.6": STATUS_PARTLY_REAL,
                     "9.9": STATUS_UNKNOWN})
    assert {tid: cells[2] for tid, cells in summary.items()} == expected
    assert list(summary)[:-1] == list(tables)  # thesis order, unknown ids last
    s34 = summary["3.4"]
    assert s34[3] == "2 / 18 (+1 not in thesis)"
    assert float(s34[4]) == pytest.approx((abs(91.25 - 93.3) + abs(92.5 - 91.5)) / 2, abs=1e-3)
    assert s34[5] == "[table_3.4.md](tables/table_3.4.md)" and s34[6] == "02_test"
    assert summary["3.5"][4] == "—"  # no real cells: no mean |delta|
    assert summary["3.6"][6] == "03_test"
    assert summary["3.3"][3:] == ["0 / 30", "—", "—", "—"]


def test_unknown_tables_rows_and_columns_are_not_dropped(results):
    root, report = results
    text = report.read_text()
    warnings = text.split("## Warnings", 1)[1].split("## Regenerated tables", 1)[0]
    assert "Table 9.9 is not a thesis table" in warnings
    assert "'Bogus column'" in warnings and "Table 3.11" in warnings
    assert "'Ours (extra ablation)'" in warnings and "not in thesis" in warnings
    md = (root / "tables" / "table_3.4.md").read_text()
    line = next(l for l in md.splitlines() if l.startswith("| Ours (extra ablation) |"))
    assert "not in thesis" in line
    assert "Bogus column" in (root / "tables" / "table_3.11.csv").read_text()
    assert (root / "tables" / "table_9.9.csv").exists()


def test_report_links_notebooks_figures_and_other_tables(results):
    root, report = results
    text = report.read_text()
    assert "[notebooks/02_test.ipynb](notebooks/02_test.ipynb)" in text
    assert "[figures/02_example.png](figures/02_example.png)" in text
    assert "[tables/03_counts.md](tables/03_counts.md)" in text
    # every relative link resolves
    for target in re.findall(r"\]\(([^)]+)\)", text):
        assert (root / target).exists(), target
    assert re.search(r"\d{4}-\d{2}-\d{2}", text) is None  # date-free


def test_output_is_deterministic(results, tmp_path):
    root, report = results
    files = sorted(p for p in root.rglob("*") if p.is_file() and "manifest" not in p.parts)
    before = {p: p.read_bytes() for p in files}
    compare(PROFILE, base=tmp_path)
    assert {p: p.read_bytes() for p in files} == before


def test_stale_comparisons_are_removed_but_other_tables_kept(results, tmp_path):
    root, _ = results
    out = Outputs("02_test", PROFILE, base=tmp_path)  # a re-run that regenerates only Table 3.4
    out.cells([Cell("3.4", "Ours (Sparse, Skeleton)", "Accuracy", 90.0, "result", "%", "real")])
    compare(PROFILE, base=tmp_path)
    assert not (root / "tables" / "table_3.5.csv").exists() and not (root / "tables" / "table_3.5.md").exists()
    assert (root / "tables" / "table_3.6.csv").exists()  # still regenerated by 03_test
    assert (root / "tables" / "03_counts.csv").exists()
    summary = _summary((root / "REPORT.md").read_text())
    assert summary["3.5"][2] == STATUS_NONE and summary["3.4"][3] == "1 / 18"


def test_duplicates_are_warned_and_chance_level_percent_is_not(tmp_path):
    out = Outputs("04_test", PROFILE, base=tmp_path)
    # 0.49 % and 0.51 %: chance level on many classes, a real percent, not a fraction
    out.cells([Cell("5.7", "SL-DML (ours)", "Accuracy", 0.49, "result", "%", "real"),
               Cell("5.7", "SL-DML (ours)", "Accuracy", 0.51, "result", "%", "real")])
    text = compare(PROFILE, base=tmp_path).read_text()
    assert "regenerated twice" in text and "fraction" not in text and "unit" not in text.split("## Warnings")[1].split("##")[0]
    rows = _csv(tmp_path / PROFILE / "tables" / "table_5.7.csv")
    assert [r[3] for r in rows if r[0] == "SL-DML (ours)"] == ["0.51"]  # the later cell is used


def test_a_hand_written_cell_in_the_wrong_unit_is_warned_and_gets_no_delta(tmp_path):
    path = tmp_path / PROFILE / "regenerated" / "hand.csv"
    path.parent.mkdir(parents=True)
    row = dict(table="5.7", row="SL-DML (ours)", column="Accuracy", value="0.5", std="", kind="result", unit="1",
               source="real", seeds="1", note="", profile=PROFILE, revision="r", notebook="hand")
    path.write_text(",".join(LONG_COLUMNS) + "\n" + ",".join(row[c] for c in LONG_COLUMNS) + "\n")
    text = compare(PROFILE, base=tmp_path).read_text()
    assert "regenerated in '1', the thesis column is in '%'" in text
    body = {r[0]: dict(zip(CELL_COLUMNS, r)) for r in _csv(tmp_path / PROFILE / "tables" / "table_5.7.csv")[1:]}
    assert body["SL-DML (ours)"]["delta"] == "" and body["SL-DML (ours)"]["regenerated"] == "0.5"


def _kinds_results(tmp_path):
    out = Outputs("00_test", PROFILE, base=tmp_path)
    out.cells([Cell("3.2", "UTD-MHAD [CJK15]", "Classes", 27, "count", "count", "real"),
               Cell("3.2", "UTD-MHAD [CJK15]", "Samples", 861, "count", "count", "real"),
               Cell("7.2", "Circle", "Avg. Length in s", 7.0, "count", "s", "real"),
               Cell("6.3", "p", "height", 147, "property", "px", "real"),
               Cell("6.5", "sparse p", "height", 420, "property", "px", "real"),
               Cell("3.4", "Ours (Sparse, Skeleton, AIS)", "Accuracy", 90.3, "result", "%", "real"),
               Cell("7.3", "Circle, TIAGo GT", "Mean", 0.044, "result", "m", "real"),
               Cell("3.5", "Ours (Sparse)", "Accuracy", 40.0, "result", "%", "synthetic"),
               Cell("3.6", "Ours (Sparse, Raw)", "Accuracy", 9.0, "count", "%", "synthetic"),
               # a count beside a result: the table is an experiment
               Cell("3.6", "Ours (Sparse, Raw)", "mpcA", 80.0, "result", "%", "real")])
    return compare(PROFILE, base=tmp_path).read_text()


def test_status_and_headline_count_tables_by_the_kind_of_their_cells(tmp_path):
    text = _kinds_results(tmp_path)
    statuses = {tid: cells[2] for tid, cells in _summary(text).items()}
    assert statuses["3.2"] == statuses["7.2"] == STATUS_COUNTS
    assert statuses["6.3"] == statuses["6.5"] == STATUS_PROPERTIES
    assert statuses["3.4"] == statuses["7.3"] == statuses["3.6"] == STATUS_REAL
    assert statuses["3.5"] == STATUS_SYNTHETIC
    n = len(load_tables())
    assert (f"Thesis tables: {n} — experiments regenerated on real data: 3 (3.4, 3.6, 7.3); "
            f"on synthetic data: 1 (3.5); dataset counts regenerated: 2 (3.2, 7.2); "
            f"method properties only: 2 (6.3, 6.5); not yet regenerated: {n - 8}") in text
    # mean |delta| over real results only: the counts of 3.2 have deltas but no mean
    summary = _summary(text)
    assert summary["3.2"][4] == "—" and float(summary["3.4"][4]) == pytest.approx(3.0, abs=1e-6)
    assert float(summary["3.6"][4]) == pytest.approx(abs(80.0 - (load_tables()["3.6"].cell("Ours (Sparse, Raw)", "mpcA"))))
    md = (tmp_path / PROFILE / "tables" / "table_3.2.md").read_text()
    line = next(l for l in md.splitlines() if l.startswith("| UTD-MHAD [CJK15] | Samples |"))
    assert "| count |" in line and "| 861 |" in line


def test_synthetic_counts_have_their_own_status(tmp_path):
    out = Outputs("00_test", PROFILE, base=tmp_path)
    out.cells([Cell("3.2", "ARIL [Wan+19a]", "Classes", 6, "count", "count", "synthetic")])
    text = compare(PROFILE, base=tmp_path).read_text()
    assert _summary(text)["3.2"][2] == STATUS_COUNTS_SYNTHETIC
    assert "dataset counts of synthetic stand-ins: 1 (3.2)" in text


def test_no_regenerated_cells_gives_a_report_of_all_tables(tmp_path):
    text = compare(PROFILE, base=tmp_path).read_text()
    assert set(_summary(text)) == set(load_tables())
    assert all(cells[2] == STATUS_NONE for cells in _summary(text).values())


@pytest.mark.parametrize("content,match", [
    ("table,row,value\n3.4,x,1\n", "missing long-format columns"),
    (",".join(LONG_COLUMNS) + "\n3.4,x,Accuracy,abc,,result,%,real,1,,smoke,r,nb\n", "line 2: value 'abc'"),
    (",".join(LONG_COLUMNS) + "\n3.4,x,Accuracy,1,,result,%,simulated,1,,smoke,r,nb\n", "source 'simulated'"),
    (",".join(LONG_COLUMNS) + "\n3.4,x,Accuracy,1,,guess,%,real,1,,smoke,r,nb\n", "kind 'guess'"),
    (",".join(LONG_COLUMNS) + "\n3.4,x,Accuracy\n", "fewer fields"),
])
def test_malformed_long_format_raises(tmp_path, content, match):
    path = tmp_path / PROFILE / "regenerated" / "bad.csv"
    path.parent.mkdir(parents=True)
    path.write_text(content)
    with pytest.raises(DatasetFormatError, match=match) as e:
        compare(PROFILE, base=tmp_path)
    assert e.value.path.endswith("bad.csv")


def test_command_line(results, tmp_path, capsys):
    root, _ = results
    assert main(["compare", "--profile", PROFILE, "--results-base", str(tmp_path)]) == 0
    assert capsys.readouterr().out.strip() == str(root / "REPORT.md")
    (root / "regenerated" / "bad.csv").write_text("nonsense\n")
    assert main(["compare", "--profile", PROFILE, "--results-base", str(tmp_path)]) == 2
    assert "bad.csv" in capsys.readouterr().err


def test_cells_scored_on_the_available_subset_carry_the_subset_warning(tmp_path):
    from thesis_lib.data.pku_mmd_videos import SUBSET_SUFFIX

    out = Outputs("05_test", PROFILE, base=tmp_path)
    title = "PKU-MMD cross-view" + SUBSET_SUFFIX
    out.cells([Cell("6.3", "pva", "nRM TSSI 3×RGB mAP_video", 45.0, "result", "%", "real", note=f"ours, {title}")])
    Outputs("03_test", PROFILE, base=tmp_path).cells([Cell("3.6", "Ours (Sparse, Raw)", "Accuracy", 95.0, "result",
                                                            "%", "real")])
    report = compare(PROFILE, base=tmp_path).read_text()
    subset = (tmp_path / PROFILE / "tables" / "table_6.3.md").read_text()
    full = (tmp_path / PROFILE / "tables" / "table_3.6.md").read_text()
    assert "**Subset of the test set" in subset and "**Subset of the test set" not in full
    assert report.count("**Subset of the test set") == 1  # in REPORT.md's copy of Table 6.3 only
