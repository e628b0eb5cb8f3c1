"""The transcribed thesis tables (params/thesis_tables.yaml) against the thesis text.

Three layers: the shape of every table is pinned here explicitly (a dropped row or column
fails); every transcribed value is found, in order and in its column position, in the table's
body in ../shared/thesis/thesis.txt; and a few cells per chapter are pinned by name.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

import pytest

from thesis_lib.config import REPO_ROOT
from thesis_lib.thesis.tables import ThesisTableError, load_tables, table_sort_key

THESIS_TXT = REPO_ROOT.parent / "shared" / "thesis" / "thesis.txt"

#: (rows, value columns) of every numeric table, counted in the thesis text.
SHAPES = {
    "3.2": (8, 4), "3.3": (15, 2), "3.4": (18, 1), "3.5": (5, 1), "3.6": (4, 2), "3.7": (10, 1),
    "3.8": (7, 1), "3.9": (9, 1), "3.10": (7, 2), "3.11": (8, 11),
    "4.1": (19, 1), "4.2": (13, 2), "4.3": (5, 2),
    "5.1": (5, 2), "5.2": (6, 1), "5.3": (6, 3), "5.4": (4, 1), "5.5": (4, 1), "5.6": (7, 1),
    "5.7": (7, 1), "5.8": (5, 3), "5.9": (8, 3), "5.10": (8, 1),
    "6.1": (4, 2), "6.2": (6, 4), "6.3": (7, 3), "6.4": (3, 2), "6.5": (4, 3), "6.6": (5, 1),
    "7.2": (24, 3), "7.3": (20, 4),
}

#: (table, row, column, value): cells pinned by name, a few per chapter.
SPOT_VALUES = [
    ("3.2", "NTU RGB+D 120 [Liu+20a]", "Samples", 114480),
    ("3.3", "Ours (Sparse, AIS)", "CV", 71.6),
    ("3.4", "Ours (Sparse, Inertial, AIS)", "Accuracy", 81.6),
    ("3.4", "Ours (Dense, Fused, AIS)", "Accuracy", 91.9),
    ("3.6", "Ours (Dense, Raw)", "mpcA", 84.57),
    ("3.11", "Ours (Dense)", "NTU 60 CS", 83.3),
    ("3.11", "Ehatisham et al. [Eha+19]", "UTD-MHAD Fused", 98.3),
    ("3.11", "Imran et al. [IR20]", "#", 3),
    ("4.1", "Skeleton + IMU (Center)", "Acc", 94.42),
    ("4.2", "Skl+Acc(W)", "F1-Measure", 89.55),
    ("4.3", "checking_time", "Skl + Acc", 96.58),
    ("5.1", "100", "SL-DML (α, β = 0.5)", 50.9),
    ("5.3", "11 train / 16 val", "Inertial", 43.3),
    ("5.8", "20", "Skeleton-DML", 28.6),
    ("5.9", "Skeleton-DML (Rot, MS)", "256", 58.0),
    ("6.2", "TSSI, nRM", "grayC mAP_video", 52.4),
    ("6.3", "pva", "height", 420),
    ("6.6", "nRM TSSI 2×RGB pa both (ours)", "mAP @ ω = 0.5", 79.0),
    ("7.2", "Pick and Place", "Total Length in m", 96.91),
    ("7.3", "ZickZack, TIAGo GT", "Min", 0.001),
]

#: Printed cells that do not parse to the transcribed value, with what is printed instead.
PRINTED_OTHERWISE = {("3.2", "Kinetics 400 [CZ17; YXL18]", "Samples"): 260.0}  # "260.000" (German separator)


@pytest.fixture(scope="module")
def tables():
    return load_tables()


@pytest.fixture(scope="module")
def thesis_lines():
    if not THESIS_TXT.exists():
        msg = f"thesis text not found at {THESIS_TXT}"
        if os.environ.get("CI", "").lower() == "true":
            pytest.fail(msg)
        pytest.skip(msg)
    return THESIS_TXT.read_text(encoding="utf-8").splitlines()


# -- the file itself ---------------------------------------------------------------------------

def test_every_numeric_table_present_with_its_shape(tables):
    assert list(tables) == sorted(SHAPES, key=table_sort_key)
    shapes = {tid: t.shape for tid, t in tables.items()}
    assert shapes == SHAPES


def test_rows_are_well_formed(tables):
    for tid, t in tables.items():
        assert t.caption and t.units, tid
        assert len(set(t.row_names)) == len(t.rows), tid
        assert t.ours_rows, f"table {tid} has no row of the thesis's own"
        for r in t.rows:
            assert len(r.values) == len(t.columns)
            assert any(v is not None for v in r.values), (tid, r.name)
            assert set(r.text) <= set(t.text_columns)
            assert "<i>" not in r.name and "$" not in r.name, (tid, r.name)


@pytest.mark.parametrize("tid,row,column,value", SPOT_VALUES)
def test_spot_values(tables, tid, row, column, value):
    assert tables[tid].cell(row, column) == pytest.approx(value)


def test_missing_cells_are_null(tables):
    assert tables["3.11"].cell("Ours (Sparse)", "NTU 60 CS") is None
    assert tables["4.2"].cell("SAKDN [Liu+21b]", "Acc") is None
    assert tables["3.2"].cell("ETRI Activity [Jan+20]", "Setups") is None


def test_ours_marks_the_thesis_methods(tables):
    assert [r.name for r in tables["3.3"].ours_rows] == ["Ours (Sparse, AIS)", "Ours (Dense)"]
    assert [r.name for r in tables["5.7"].ours_rows] == ["SL-DML (ours)", "Skeleton-DML (ours)"]
    assert [r.name for r in tables["6.6"].ours_rows] == ["nRM TSSI 3×RGB pva (ours)", "nRM TSSI 2×RGB pa both (ours)"]
    assert not tables["4.1"].is_ours("PoseMap [LY18]", "Acc")
    # Tables 5.1 / 5.8: the related-work baseline is a column of the same rows.
    assert not tables["5.1"].is_ours("100", "APSR [Liu+20a]")
    assert tables["5.1"].is_ours("100", "SL-DML (α, β = 0.5)")
    assert tables["5.8"].is_ours("40", "Skeleton-DML")


def test_lookup_errors_name_the_table(tables):
    with pytest.raises(KeyError, match="3.4"):
        tables["3.4"].cell("No such approach", "Accuracy")
    with pytest.raises(KeyError, match="Skeleton"):
        tables["3.4"].cell("Ours (Sparse, Skeleton)", "Skeleton")


# -- against the thesis text -------------------------------------------------------------------

CAPTION = re.compile(r"^Table (\d+\.\d+): ")
NUMBER = re.compile(r"^-?\d{1,3}(?:,\d{3})+$|^-?\d+(?:\.\d+)?$")


def _printed_number(cell: str) -> float | None:
    """The number a body cell prints ('93.3', '114,480', '147px', '<i>4</i>'), else None."""
    s = re.sub(r"</?i>", "", cell).replace("¹", "").replace("²", "").replace("³", "").strip()
    s = re.sub(r"px$", "", s)
    return float(s.replace(",", "")) if NUMBER.match(s) else None


def _is_blank(cell: str) -> bool:
    return cell.strip() in ("", "-")


def _table_body(lines: list[str], tid: str) -> list[str]:
    """The tab-separated block of Table ``tid``: the one starting within 4 lines after its caption,
    else the nearest one before it (Tables 3.7-3.9 and 4.3 print the body first), never across
    another caption."""
    cap = next(i for i, line in enumerate(lines) if line.startswith(f"Table {tid}: "))
    captions = [i for i, line in enumerate(lines) if CAPTION.match(line)]
    blocks, start = [], None
    for i, line in enumerate(lines + [""]):
        if "\t" in line and start is None:
            start = i
        elif "\t" not in line and start is not None:
            blocks.append((start, i - 1))
            start = None
    after = [(a, b) for a, b in blocks if cap < a <= cap + 4 and not any(cap < c < a for c in captions)]
    before = [(a, b) for a, b in blocks if b < cap and not any(b < c < cap for c in captions)]
    assert after or before, f"no table body found for Table {tid}"
    a, b = after[0] if after else before[-1]
    return lines[a:b + 1]


def _matches(cells: list[str], values, printed) -> bool:
    """Whether ``values`` (None for blank) occur as consecutive cells after the first one."""
    n = len(values)
    for k in range(1, len(cells) - n + 1):
        window = cells[k:k + n]
        if all(_is_blank(c) if v is None else _printed_number(c) == pytest.approx(p)
               for c, v, p in zip(window, values, printed)):
            return True
    return False


def _matched_lines(t, body) -> dict[str, str]:
    """Each transcribed row -> the body line printing its values (rows in order, one line each)."""
    data_lines = [i for i, line in enumerate(body) if i > 0
                  and any(_printed_number(c) is not None for c in line.split("\t")[1:])]
    assert len(data_lines) == len(t.rows), (f"Table {t.id}: {len(data_lines)} numeric lines in the thesis, "
                                            f"{len(t.rows)} rows transcribed")
    pos, found = 0, {}
    for r in t.rows:
        printed = [PRINTED_OTHERWISE.get((t.id, r.name, c), v) for c, v in zip(t.columns, r.values)]
        hit = next((i for i in data_lines if i >= pos and _matches(body[i].split("\t"), r.values, printed)), None)
        assert hit is not None, f"Table {t.id}, row {r.name!r}: values {r.values} not found in order"
        tokens = [w for w in re.findall(r"[A-Za-z0-9]+", r.name) if len(w) >= 2] or [r.name]
        assert any(w.lower() in body[hit].lower() for w in tokens), (t.id, r.name, body[hit])
        found[r.name] = body[hit]
        pos = hit + 1
    return found


def test_every_value_is_in_the_thesis_body(tables, thesis_lines):
    for tid, t in tables.items():
        _matched_lines(t, _table_body(thesis_lines, tid))


#: Tables whose body marks exactly the thesis's own rows in italics (elsewhere italics is notation).
OURS_IN_ITALICS = ("3.3", "3.4", "3.5", "3.7", "3.8", "3.9", "3.10", "3.11", "5.7", "6.6")


@pytest.mark.parametrize("tid", OURS_IN_ITALICS)
def test_ours_agrees_with_the_italics(tables, thesis_lines, tid):
    t = tables[tid]
    for name, line in _matched_lines(t, _table_body(thesis_lines, tid)).items():
        assert line.startswith("<i>") == t.row(name).ours, (tid, name, line)


def test_captions_are_the_thesis_captions(tables, thesis_lines):
    printed = {m.group(1): line[m.end():] for line in thesis_lines if (m := CAPTION.match(line))}
    for tid, t in tables.items():
        text = re.sub(r"\*", "", printed[tid])  # emphasis markup
        assert text.startswith(t.caption), (tid, t.caption, text)


# -- validation --------------------------------------------------------------------------------

GOOD = """
tables:
  "9.1":
    caption: "A test table."
    units: "%"
    columns: ["A", "B"]
    rows:
      - {name: "Ours", ours: true, values: [1.0, null]}
      - {name: "Them [X]", ours: false, values: [2, 3.5]}
"""


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "tables.yaml"
    path.write_text(text)
    return path


def test_load_small_file(tmp_path):
    t = load_tables(_write(tmp_path, GOOD))["9.1"]
    assert t.shape == (2, 2)
    assert t.cell("Them [X]", "A") == 2.0 and t.cell("Ours", "B") is None
    assert [r.name for r in t.ours_rows] == ["Ours"]
    assert t.row_header == "Approach"


@pytest.mark.parametrize("bad,match", [
    (GOOD.replace("[2, 3.5]", "[2]"), "1 values for 2 columns"),
    (GOOD.replace('"Them [X]"', '"Ours"'), "duplicate row name"),
    (GOOD.replace("3.5]", "'3.5']"), "not a finite number"),
    (GOOD.replace("[1.0, null]", "[.nan, null]"), "not a finite number"),
    (GOOD.replace('"9.1":', "9.1:"), "quoted strings"),
    (GOOD.replace("ours: true", "ours: yes please"), "ours must be"),
    (GOOD.replace('units: "%"', 'unit: "%"'), "unknown keys"),
])
def test_schema_violations_raise(tmp_path, bad, match):
    with pytest.raises(ThesisTableError, match=match):
        load_tables(_write(tmp_path, bad))
