"""The thesis's numeric tables as data: ``params/thesis_tables.yaml``.

Every numeric table of Memmesheimer (2022) (Tables 3.2-3.11, 4.1-4.3, 5.1-5.10, 6.1-6.6, 7.2,
7.3) is transcribed there from the thesis text, so that regenerated numbers can be set beside
the printed ones (:mod:`thesis_lib.thesis.compare`). Notebooks write regenerated cells with the
row and column names defined here.

Schema of the YAML file (also documented at its top)::

    tables:
      "3.4":
        caption: "Results on UTD-MHAD. Units are in %."
        units: "%"                   # unit of the value columns ("%", "m", "count", "mixed")
        column_units: {"#": "count"} # optional, per-column units where they differ
        row_header: "Approach"       # optional, header of the row-name column
        columns: ["Accuracy"]        # value columns (multi-level headers joined with " ")
        text_columns: ["Marks"]      # optional non-numeric columns, given per row in ``text``
        ours_columns: [...]          # optional: "ours" is a column, not a row (Tables 5.1, 5.8)
        rows:
          - {name: "Ours (Sparse, Skeleton, AIS)", ours: true, values: [93.3]}
          - {name: "Zhao et al. [Zha+19b]", ours: false, values: [92.8], text: {...}}
        notes: "..."                 # optional: what is odd in the source

``values`` are aligned with ``columns``; ``null`` stands for a '-' or an empty cell. ``ours``
marks the thesis's own methods; where a table puts related work and the thesis side by side in
columns of the same row (Tables 5.1 and 5.8), ``ours_columns`` names the thesis's columns and a
cell is the thesis's own iff its row is ours and its column is one of those.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from ..config import REPO_ROOT

DEFAULT_PATH = REPO_ROOT / "params" / "thesis_tables.yaml"
DEFAULT_ROW_HEADER = "Approach"

_TABLE_KEYS = {"caption", "units", "column_units", "row_header", "columns", "text_columns",
               "ours_columns", "rows", "notes"}
_ROW_KEYS = {"name", "ours", "values", "text"}


class ThesisTableError(ValueError):
    """``params/thesis_tables.yaml`` does not follow the schema (says which table and row)."""

    def __init__(self, path: str | Path, where: str, what: str):
        self.path, self.where, self.what = str(path), where, what
        super().__init__(f"{self.path}: {where}: {what}")


@dataclass(frozen=True)
class ThesisRow:
    """One row of a thesis table: its name, whether it is the thesis's own, its values."""

    name: str
    ours: bool
    values: tuple[float | None, ...]
    text: dict[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class ThesisTable:
    """One numeric table of the thesis, as printed."""

    id: str
    caption: str
    units: str
    columns: tuple[str, ...]
    rows: tuple[ThesisRow, ...]
    text_columns: tuple[str, ...] = ()
    ours_columns: tuple[str, ...] = ()
    column_units: dict[str, str] = field(default_factory=dict)
    row_header: str = DEFAULT_ROW_HEADER
    notes: str = ""

    @property
    def row_names(self) -> tuple[str, ...]:
        return tuple(r.name for r in self.rows)

    @property
    def ours_rows(self) -> tuple[ThesisRow, ...]:
        """The rows that hold the thesis's own results."""
        return tuple(r for r in self.rows if r.ours)

    @property
    def shape(self) -> tuple[int, int]:
        """(number of rows, number of value columns)."""
        return len(self.rows), len(self.columns)

    def row(self, name: str) -> ThesisRow:
        for r in self.rows:
            if r.name == name:
                return r
        raise KeyError(f"Table {self.id} has no row {name!r}; rows: {list(self.row_names)}")

    def has_cell(self, row: str, column: str) -> bool:
        return row in self.row_names and column in self.columns

    def cell(self, row: str, column: str) -> float | None:
        """The printed value of (row, column); None where the thesis prints '-' or nothing."""
        if column not in self.columns:
            raise KeyError(f"Table {self.id} has no column {column!r}; columns: {list(self.columns)}")
        return self.row(row).values[self.columns.index(column)]

    def is_ours(self, row: str, column: str) -> bool:
        """Whether the cell (row, column) is a result of the thesis's own method."""
        if not self.row(row).ours:
            return False
        return not self.ours_columns or column in self.ours_columns

    def unit(self, column: str) -> str:
        return self.column_units.get(column, self.units)

    def cells(self):
        """(row, column, value) for every cell, in the thesis's order, '-' cells included as None."""
        for r in self.rows:
            for c, v in zip(self.columns, r.values):
                yield r.name, c, v


def table_sort_key(table_id: str) -> tuple:
    """Order ids as the thesis does (3.2 < 3.10 < 4.1); ids that are not ``N.M`` come last."""
    parts = table_id.split(".")
    if all(p.isdigit() for p in parts):
        return (0, *map(int, parts))
    return (1, table_id)


def _number(path, where, x) -> float | None:
    if x is None:
        return None
    if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
        raise ThesisTableError(path, where, f"value {x!r} is not a finite number or null")
    return float(x)


def _str_list(path, where, x) -> tuple[str, ...]:
    if x is None:
        return ()
    if not isinstance(x, list) or not all(isinstance(s, str) for s in x):
        raise ThesisTableError(path, where, f"expected a list of strings, got {x!r}")
    if len(set(x)) != len(x):
        raise ThesisTableError(path, where, f"duplicate names in {x!r}")
    return tuple(x)


def _parse_table(path, table_id: str, spec) -> ThesisTable:
    where = f"table {table_id}"
    if not isinstance(spec, dict):
        raise ThesisTableError(path, where, "expected a mapping")
    unknown = set(spec) - _TABLE_KEYS
    if unknown:
        raise ThesisTableError(path, where, f"unknown keys {sorted(unknown)}")
    for key in ("caption", "units", "columns", "rows"):
        if key not in spec:
            raise ThesisTableError(path, where, f"missing {key!r}")
    columns = _str_list(path, f"{where}.columns", spec["columns"])
    if not columns:
        raise ThesisTableError(path, f"{where}.columns", "a table needs at least one value column")
    text_columns = _str_list(path, f"{where}.text_columns", spec.get("text_columns"))
    ours_columns = _str_list(path, f"{where}.ours_columns", spec.get("ours_columns"))
    if set(ours_columns) - set(columns):
        raise ThesisTableError(path, f"{where}.ours_columns", f"not value columns: {sorted(set(ours_columns) - set(columns))}")
    column_units = spec.get("column_units") or {}
    if not isinstance(column_units, dict) or set(column_units) - set(columns):
        raise ThesisTableError(path, f"{where}.column_units", "must map value columns to units")
    if not isinstance(spec["rows"], list) or not spec["rows"]:
        raise ThesisTableError(path, f"{where}.rows", "expected a non-empty list")
    rows, seen = [], set()
    for i, r in enumerate(spec["rows"]):
        rwhere = f"{where}.rows[{i}]"
        if not isinstance(r, dict) or set(r) - _ROW_KEYS or not {"name", "ours", "values"} <= set(r):
            raise ThesisTableError(path, rwhere, f"expected keys name, ours, values (and text), got {r!r}")
        name = r["name"]
        if not isinstance(name, str) or not name:
            raise ThesisTableError(path, rwhere, f"row name must be a non-empty string, got {name!r}")
        if name in seen:
            raise ThesisTableError(path, rwhere, f"duplicate row name {name!r}")
        seen.add(name)
        if not isinstance(r["ours"], bool):
            raise ThesisTableError(path, rwhere, f"ours must be true or false, got {r['ours']!r}")
        values = r["values"]
        if not isinstance(values, list) or len(values) != len(columns):
            raise ThesisTableError(path, rwhere, f"{name!r}: {len(values) if isinstance(values, list) else values!r} "
                                                 f"values for {len(columns)} columns")
        text = r.get("text") or {}
        if not isinstance(text, dict) or set(text) - set(text_columns):
            raise ThesisTableError(path, rwhere, f"{name!r}: text keys must be among text_columns {list(text_columns)}")
        if not all(isinstance(v, str) for v in text.values()):
            raise ThesisTableError(path, rwhere, f"{name!r}: text values must be strings")
        rows.append(ThesisRow(name=name, ours=r["ours"],
                              values=tuple(_number(path, f"{rwhere}.values[{j}]", v) for j, v in enumerate(values)),
                              text=dict(text)))
    return ThesisTable(id=table_id, caption=str(spec["caption"]), units=str(spec["units"]), columns=columns,
                       rows=tuple(rows), text_columns=text_columns, ours_columns=ours_columns,
                       column_units=dict(column_units), row_header=str(spec.get("row_header", DEFAULT_ROW_HEADER)),
                       notes=str(spec.get("notes", "")).strip())


def load_tables(path: str | Path | None = None) -> dict[str, ThesisTable]:
    """All transcribed thesis tables, by id ("3.4"), in the thesis's order; validated.

    Raises :class:`ThesisTableError` where the file breaks the schema: a row whose number of
    values differs from the number of columns, a duplicate row name, a value that is not a
    number or null.
    """
    path = Path(path) if path is not None else DEFAULT_PATH
    with open(path, encoding="utf-8") as f:
        doc = yaml.safe_load(f)
    if not isinstance(doc, dict) or not isinstance(doc.get("tables"), dict):
        raise ThesisTableError(path, "top level", "expected a mapping with key 'tables'")
    tables = {}
    for table_id, spec in doc["tables"].items():
        if not isinstance(table_id, str):
            raise ThesisTableError(path, f"table {table_id!r}", "table ids must be quoted strings (\"3.10\", not 3.1)")
        tables[table_id] = _parse_table(path, table_id, spec)
    return dict(sorted(tables.items(), key=lambda kv: table_sort_key(kv[0])))


__all__ = ["ThesisTable", "ThesisRow", "ThesisTableError", "load_tables", "table_sort_key", "DEFAULT_PATH"]
