"""thesis_lib.thesis.compare: regenerated long-format cells beside the thesis tables."""

from __future__ import annotations

import csv
import re

import numpy as np
import pytest

from thesis_lib.__main__ import main
from thesis_lib.data.errors import DatasetFormatError
from thesis_lib.outputs import LONG_COLUMNS, Outputs
from thesis_lib.thesis.compare import (CELL_COLUMNS, STATUS_NONE, STATUS_PARTLY_REAL, STATUS_REAL,
                                       STATUS_SYNTHETIC, STATUS_UNKNOWN, compare)
from thesis_lib.thesis.tables import load_tables

PROFILE = "smoke"


@pytest.fixture
def results(tmp_path):
    """A results tree as two notebooks would leave it, and its comparison."""
    out = Outputs("02_test", PROFILE, base=tmp_path)
    out.rows("3.4", [{"row": "Ours (Sparse, Skeleton, AIS)", "column": "Accuracy", "value": 91.25, "std": 0.75},
                     {"row": "Ours (Dense, Fused)", "column": "Accuracy", "value": 92.5},
                     {"row": "Ours (extra ablation)", "column": "Accuracy", "value": 50.0}],
             source="real", seeds=3)
    out.rows("3.5", [{"row": "Ours (Sparse)", "column": "Accuracy", "value": 40.0}], source="synthetic")
    out.rows("3.11", [{"row": "Ours (Sparse)", "column": "Bogus column", "value": 1.0}], source="real")
    out.rows("9.9", [{"row": "x", "column": "y", "value": 1.0}], source="synthetic")
    out.figure(np.zeros((4, 4, 3), dtype=np.uint8), "02_example", source="synthetic")
    other = Outputs("03_test", PROFILE, base=tmp_path)
    other.rows("3.6", [{"row": "Ours (Sparse, Raw)", "column": "Accuracy", "value": 95.0}], source="real")
    other.rows("3.6", [{"row": "Ours (Sparse, Raw)", "column": "mpcA", "value": 80.0}], source="synthetic")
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
    assert tuple(rows[0]) == CELL_COLUMNS == ("row", "column", "thesis", "regenerated", "std", "delta", "source", "seeds")
    body = {(r[0], r[1]): r for r in rows[1:]}
    # 18 thesis rows x 1 column, plus the extra regenerated row
    assert len(rows) - 1 == 19
    r = dict(zip(CELL_COLUMNS, body[("Ours (Sparse, Skeleton, AIS)", "Accuracy")]))
    assert float(r["thesis"]) == 93.3 and float(r["regenerated"]) == 91.25 and float(r["std"]) == 0.75
    assert float(r["delta"]) == pytest.approx(91.25 - 93.3)
    assert (r["source"], r["seeds"]) == ("real", "3")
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
    out.rows("3.4", [{"row": "Ours (Sparse, Skeleton)", "column": "Accuracy", "value": 90.0}], source="real")
    compare(PROFILE, base=tmp_path)
    assert not (root / "tables" / "table_3.5.csv").exists() and not (root / "tables" / "table_3.5.md").exists()
    assert (root / "tables" / "table_3.6.csv").exists()  # still regenerated by 03_test
    assert (root / "tables" / "03_counts.csv").exists()
    summary = _summary((root / "REPORT.md").read_text())
    assert summary["3.5"][2] == STATUS_NONE and summary["3.4"][3] == "1 / 18"


def test_duplicates_and_fractions_are_warned(tmp_path):
    out = Outputs("04_test", PROFILE, base=tmp_path)
    out.rows("5.7", [{"row": "SL-DML (ours)", "column": "Accuracy", "value": 0.49},
                     {"row": "SL-DML (ours)", "column": "Accuracy", "value": 0.51}], source="real")
    text = compare(PROFILE, base=tmp_path).read_text()
    assert "regenerated twice" in text and "looks like a fraction" in text
    rows = _csv(tmp_path / PROFILE / "tables" / "table_5.7.csv")
    assert [r[3] for r in rows if r[0] == "SL-DML (ours)"] == ["0.51"]  # the later cell is used


def test_no_regenerated_cells_gives_a_report_of_all_tables(tmp_path):
    text = compare(PROFILE, base=tmp_path).read_text()
    assert set(_summary(text)) == set(load_tables())
    assert all(cells[2] == STATUS_NONE for cells in _summary(text).values())


@pytest.mark.parametrize("content,match", [
    ("table,row,value\n3.4,x,1\n", "missing long-format columns"),
    (",".join(LONG_COLUMNS) + "\n3.4,x,Accuracy,abc,,real,1,smoke,r,nb\n", "line 2: value 'abc'"),
    (",".join(LONG_COLUMNS) + "\n3.4,x,Accuracy,1,,simulated,1,smoke,r,nb\n", "source 'simulated'"),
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
