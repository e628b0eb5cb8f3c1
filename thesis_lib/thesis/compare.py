"""Set regenerated numbers beside the thesis's and write ``results/<profile>/REPORT.md``.

Notebooks write the cells they regenerate in long format through
:meth:`thesis_lib.outputs.Outputs.cells` to ``results/<profile>/regenerated/<notebook>.csv``
(columns :data:`thesis_lib.outputs.LONG_COLUMNS`). This module reads all of them and, for every
thesis table with regenerated cells, writes

* ``tables/table_<id>.csv``: one line per cell, columns ``row, column, thesis, regenerated,
  std, delta, kind, unit, source, seeds`` with ``delta = regenerated - thesis`` where both
  exist in the same unit;
* ``tables/table_<id>.md``: the same side by side for reading, headed by profile, revision and
  data source, with a bold warning where the cells come from synthetic data (their deltas are
  shown but are not comparable with the thesis);

``tables/findings.{csv,md}``: the thesis's qualitative findings (orderings of cells, e.g. "pva
beats p"), each checked on the thesis's numbers and on ours (:mod:`thesis_lib.thesis.findings`);
and ``REPORT.md``, which lists every thesis table of ``params/thesis_tables.yaml`` with its
status, the findings, the regenerated tables side by side, the executed notebooks and the figures.

A table's status says what its cells are (``Cell.kind``), because a dataset count or an image
height is not a reproduced experiment: an *experiment* (any ``result`` cell) on real data, on
synthetic data, or partly real; else *dataset counts* (``count`` cells); else *method
properties only* (``property`` cells, e.g. the image heights of Tables 6.3/6.5); else not yet
regenerated. Mean |delta| is taken over real ``result`` cells only. A cell whose unit is not its
thesis column's (``Outputs.cells`` refuses those; a hand-written file might not) is warned about
and gets no delta.

Nothing is dropped silently: a cell of an unknown table, or a column the thesis table does not
have, is a warning in the report; a row the thesis does not have (an extra ablation) is kept and
flagged "not in thesis". The output is a function of the regenerated files and the git revision
only (no dates), so re-running it on the same results gives identical bytes.
"""

from __future__ import annotations

import argparse
import csv
import math
import re
import sys
from dataclasses import dataclass, field
from pathlib import Path

from ..config import PROFILES, check_profile, git_revision, results_dir
from ..data.errors import DatasetFormatError
from ..data.pku_mmd_videos import SUBSET_SUFFIX
from ..experiments.base import KINDS
from ..outputs import LONG_COLUMNS, SOURCES, _csv_text, atomic_write_bytes, markdown_table
from . import findings as thesis_findings
from .shards import pool_seed_shards
from .tables import ThesisTable, load_tables, table_sort_key

CELL_COLUMNS = ("row", "column", "thesis", "regenerated", "std", "delta", "kind", "unit", "source", "seeds")
#: The header of comparison CSVs written before cells had kinds and units (recognised when stale).
_OLD_CELL_COLUMNS = ("row", "column", "thesis", "regenerated", "std", "delta", "source", "seeds")
STATUS_REAL = "experiment regenerated on real data"
STATUS_SYNTHETIC = "experiment regenerated on synthetic data (not comparable)"
STATUS_PARTLY_REAL = "experiment partly on real data"
STATUS_COUNTS = "dataset counts regenerated"
STATUS_COUNTS_SYNTHETIC = "dataset counts of synthetic stand-ins (not comparable)"
STATUS_PROPERTIES = "method properties only"
STATUS_NONE = "not yet regenerated"
STATUS_UNKNOWN = "not a thesis table"
UNIT_DIFFERS = "unit differs from the thesis"
NOT_IN_THESIS = "not in thesis"
NO_THESIS_VALUE = "thesis prints no value"
SYNTHETIC_WARNING = ("**Warning: cells marked synthetic were computed on synthetic stand-in data, not on the "
                     "thesis's datasets; their deltas are not comparable with the thesis.**")
#: A cell whose note names this was scored on the test files present, not the whole test set.
SUBSET_MARK = SUBSET_SUFFIX.strip(" ()")
SUBSET_WARNING = ("**Subset of the test set: cells whose note says \"{mark}\" were scored on the test videos "
                  "present under the data root, not on the thesis's full test set; their deltas compare "
                  "different test sets.**").format(mark=SUBSET_MARK)
#: First line of every Markdown file this module writes, so a later run recognises its own files.
MARKER = "<!-- written by thesis_lib.thesis.compare -->"
IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".svg", ".pdf", ".gif")


# -- reading ----------------------------------------------------------------------------------

@dataclass(frozen=True)
class RegeneratedCell:
    """One regenerated cell as a notebook wrote it, with where it was read from."""

    table: str
    row: str
    column: str
    value: float
    std: float | None
    kind: str  # result | count | property
    unit: str
    source: str
    seeds: str
    note: str
    profile: str
    revision: str
    notebook: str  # ", "-joined where seed shards were pooled (:mod:`thesis_lib.thesis.shards`)
    origin: str  # "<file>:<line>"

    @property
    def notebook_names(self) -> tuple[str, ...]:
        """The notebook (part) names that wrote the cell: more than one for pooled seed shards."""
        return tuple(self.notebook.split(", "))

    @property
    def revision_names(self) -> tuple[str, ...]:
        """The git revisions of those notebooks: more than one where pooled shards ran at several."""
        return tuple(self.revision.split(", "))


def _float(text: str, path: Path, where: str, what: str, optional: bool = False) -> float | None:
    text = text.strip()
    if optional and text == "":
        return None
    try:
        return float(text)
    except ValueError:
        raise DatasetFormatError(path, where, f"{what} {text!r} is not a number") from None


def read_regenerated(root: Path) -> list[RegeneratedCell]:
    """All long-format cells under ``root/regenerated/*.csv``, files in name order.

    A file without the long-format header, or a line with a non-numeric value, an unknown data
    source or an unknown kind, raises :class:`~thesis_lib.data.errors.DatasetFormatError` naming file and line.
    """
    cells = []
    for path in sorted((root / "regenerated").glob("*.csv")):
        with open(path, newline="", encoding="utf-8") as f:
            reader = csv.DictReader(f)
            missing = [c for c in LONG_COLUMNS if c not in (reader.fieldnames or [])]
            if missing:
                raise DatasetFormatError(path, "header", f"missing long-format columns {missing}; "
                                                         f"expected {list(LONG_COLUMNS)}")
            for line, rec in enumerate(reader, start=2):
                where = f"line {line}"
                if any(rec[c] is None for c in LONG_COLUMNS):
                    raise DatasetFormatError(path, where, "fewer fields than the header")
                if rec["source"] not in SOURCES:
                    raise DatasetFormatError(path, where, f"source {rec['source']!r} is not one of {SOURCES}")
                if rec["kind"] not in KINDS:
                    raise DatasetFormatError(path, where, f"kind {rec['kind']!r} is not one of {KINDS}")
                cells.append(RegeneratedCell(
                    table=rec["table"].strip(), row=rec["row"], column=rec["column"],
                    value=_float(rec["value"], path, where, "value"),
                    std=_float(rec["std"], path, where, "std", optional=True),
                    kind=rec["kind"], unit=rec["unit"], source=rec["source"], seeds=rec["seeds"].strip(),
                    note=rec["note"], profile=rec["profile"],
                    revision=rec["revision"], notebook=rec["notebook"], origin=f"{path.name}:{line}"))
    return cells


# -- comparing --------------------------------------------------------------------------------

@dataclass
class ComparedCell:
    """One line of ``table_<id>.csv``: a thesis cell, a regenerated cell, or both."""

    row: str
    column: str
    thesis: float | None
    regenerated: RegeneratedCell | None
    ours: bool = False
    flags: tuple[str, ...] = ()

    @property
    def delta(self) -> float | None:
        if self.thesis is None or self.regenerated is None or UNIT_DIFFERS in self.flags:
            return None
        return self.regenerated.value - self.thesis


@dataclass
class TableComparison:
    """A thesis table (or an unknown table id) and what was regenerated of it."""

    id: str
    table: ThesisTable | None
    cells: list[ComparedCell] = field(default_factory=list)

    @property
    def regenerated(self) -> list[RegeneratedCell]:
        return [c.regenerated for c in self.cells if c.regenerated is not None]

    @property
    def sources(self) -> set[str]:
        return {r.source for r in self.regenerated}

    def sources_of(self, kind: str) -> set[str]:
        """The data sources of the regenerated cells of one kind."""
        return {r.source for r in self.regenerated if r.kind == kind}

    @property
    def status(self) -> str:
        """What the regenerated cells make of the table: an experiment (any ``result`` cell),
        else dataset counts, else method properties, else nothing yet."""
        if self.table is None:
            return STATUS_UNKNOWN
        results = self.sources_of("result")
        if results:
            return {frozenset({"real"}): STATUS_REAL,
                    frozenset({"synthetic"}): STATUS_SYNTHETIC}.get(frozenset(results), STATUS_PARTLY_REAL)
        counts = self.sources_of("count")
        if counts:
            return STATUS_COUNTS if "real" in counts else STATUS_COUNTS_SYNTHETIC
        if self.sources_of("property"):
            return STATUS_PROPERTIES
        return STATUS_NONE

    @property
    def n_thesis_cells(self) -> int:
        """Cells the thesis prints a number in."""
        return 0 if self.table is None else sum(v is not None for _, _, v in self.table.cells())

    @property
    def n_regenerated_thesis_cells(self) -> int:
        """Regenerated cells that have a printed thesis number to compare with."""
        return sum(c.regenerated is not None and c.thesis is not None for c in self.cells)

    @property
    def n_no_thesis_value(self) -> int:
        """Regenerated cells of the thesis grid where the thesis prints '-' or nothing."""
        return sum(c.regenerated is not None and NO_THESIS_VALUE in c.flags for c in self.cells)

    @property
    def n_not_in_thesis(self) -> int:
        """Regenerated cells outside the thesis grid (extra rows or columns, unknown tables)."""
        return sum(c.regenerated is not None and c.thesis is None and NO_THESIS_VALUE not in c.flags
                   for c in self.cells)

    @property
    def mean_abs_delta_real(self) -> float | None:
        """Mean |delta| over the real ``result`` cells (counts and properties are not results)."""
        deltas = [abs(c.delta) for c in self.cells
                  if c.delta is not None and c.regenerated.source == "real" and c.regenerated.kind == "result"
                  and math.isfinite(c.delta)]
        return sum(deltas) / len(deltas) if deltas else None

    @property
    def notebooks(self) -> list[str]:
        return sorted({n for r in self.regenerated for n in r.notebook_names})

    @property
    def revisions(self) -> list[str]:
        return sorted({v for r in self.regenerated for v in r.revision_names})

    @property
    def file_stem(self) -> str:
        return table_file_stem(self.id)


def table_file_stem(table_id: str) -> str:
    """``table_3.4``; characters other than letters, digits, '.', '-' and '_' become '_'."""
    return "table_" + re.sub(r"[^A-Za-z0-9._-]", "_", table_id)


def build_comparisons(tables: dict[str, ThesisTable], regenerated: list[RegeneratedCell],
                      profile: str) -> tuple[list[TableComparison], list[str]]:
    """Match regenerated cells to thesis cells; returns one comparison per thesis table (in the
    thesis's order) and per unknown table id, and the warnings."""
    warnings: list[str] = []
    by_cell: dict[tuple[str, str, str], RegeneratedCell] = {}
    for cell in regenerated:
        key = (cell.table, cell.row, cell.column)
        if key in by_cell:
            warnings.append(f"Table {cell.table}, row {cell.row!r}, column {cell.column!r}: regenerated twice "
                            f"({by_cell[key].origin} and {cell.origin}); the later one ({cell.origin}) is used")
        by_cell[key] = cell
        if cell.profile != profile:
            warnings.append(f"{cell.origin}: cell of profile {cell.profile!r} found under profile {profile!r}")
        if not math.isfinite(cell.value):
            warnings.append(f"{cell.origin}: Table {cell.table}, row {cell.row!r}, column {cell.column!r}: "
                            f"value is {cell.value}")

    ids = sorted(set(tables) | {c.table for c in by_cell.values()}, key=table_sort_key)
    comparisons = []
    for tid in ids:
        table = tables.get(tid)
        mine = [c for k, c in by_cell.items() if k[0] == tid]
        comp = TableComparison(tid, table)
        if table is None:
            warnings.append(f"Table {tid} is not a thesis table (no such id in params/thesis_tables.yaml): "
                            f"{len(mine)} cell(s) from {', '.join(sorted({c.notebook for c in mine}))} "
                            f"are listed under it but compared with nothing")
            comp.cells = [ComparedCell(c.row, c.column, None, c, flags=("unknown table",))
                          for c in sorted(mine, key=lambda c: (c.row, c.column))]
            comparisons.append(comp)
            continue
        # The thesis's cells in its order; a '-' cell only where something was regenerated for it.
        for row, column, value in table.cells():
            cell = by_cell.get((tid, row, column))
            if value is None and cell is None:
                continue
            flags = []
            if value is None:
                flags.append(NO_THESIS_VALUE)
            if cell is not None and cell.unit != table.unit(column):
                warnings.append(f"Table {tid}, row {row!r}, column {column!r} ({cell.origin}): regenerated in "
                                f"{cell.unit!r}, the thesis column is in {table.unit(column)!r}: no delta")
                flags.append(UNIT_DIFFERS)
            comp.cells.append(ComparedCell(row, column, value, cell, ours=table.is_ours(row, column),
                                           flags=tuple(flags)))
        extras = sorted((c for c in mine if not table.has_cell(c.row, c.column)),
                        key=lambda c: (c.row not in table.row_names, c.row, c.column))
        extra_rows: dict[str, list[RegeneratedCell]] = {}
        for cell in extras:
            flags = []
            if cell.row not in table.row_names:
                flags.append(NOT_IN_THESIS)
                extra_rows.setdefault(cell.row, []).append(cell)
            if cell.column not in table.columns:
                flags.append("column not in thesis")
                warnings.append(f"Table {tid}: column {cell.column!r} (row {cell.row!r}, {cell.origin}) is not a "
                                f"column of the thesis table; columns: {list(table.columns)}")
            comp.cells.append(ComparedCell(cell.row, cell.column, None, cell, flags=tuple(flags)))
        for row, cells in extra_rows.items():  # one warning per extra row, not per cell
            warnings.append(f"Table {tid}: row {row!r} ({len(cells)} cell(s): {', '.join(c.column for c in cells)}; "
                            f"{cells[0].origin}) is {NOT_IN_THESIS}: kept and flagged")
        comparisons.append(comp)
    return comparisons, warnings


# -- writing ----------------------------------------------------------------------------------

def _csv_number(x: float | None) -> str:
    # 10 significant digits: full precision for any metric, without binary noise in deltas.
    return "" if x is None else f"{x:.10g}"


#: Units whose values are whole numbers: shown without a decimal point.
WHOLE_UNITS = ("count", "px")


def _md_number(x: float | None, unit: str = "") -> str:
    if x is None:
        return ""
    if not math.isfinite(x):
        return str(x)
    if float(x).is_integer() and abs(x) < 1e15:
        return str(int(x)) if unit in WHOLE_UNITS or abs(x) >= 1000 else f"{x:.1f}"
    return f"{x:.1f}" if abs(x) >= 1000 else f"{x:.4g}"


def table_csv(comp: TableComparison) -> str:
    import io

    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(CELL_COLUMNS)
    for c in comp.cells:
        r = c.regenerated
        w.writerow([c.row, c.column, _csv_number(c.thesis), _csv_number(r.value if r else None),
                    _csv_number(r.std if r else None), _csv_number(c.delta), r.kind if r else "",
                    r.unit if r else "", r.source if r else "", r.seeds if r else ""])
    return buf.getvalue()


def _table_title(comp: TableComparison) -> str:
    caption = comp.table.caption if comp.table else "(not a thesis table)"
    return f"Table {comp.id}: {caption}"


def table_markdown_body(comp: TableComparison, profile: str, heading: str = "#") -> str:
    """The side-by-side Markdown of one table (used in its twin file and in REPORT.md)."""
    t = comp.table
    units = t.units if t else "?"
    if t and t.column_units:
        units += " (" + ", ".join(f"{k}: {v}" for k, v in t.column_units.items()) + ")"
    sources = sorted(comp.sources)
    lines = [f"{heading} {_table_title(comp)}", "",
             f"Profile `{profile}` · revision {', '.join(f'`{r}`' for r in comp.revisions) or '—'} · "
             f"data: {', '.join(sources) or '—'} · notebook: {', '.join(comp.notebooks) or '—'} · "
             f"units: {units} · status: {comp.status}", ""]
    if "synthetic" in sources:
        lines += [SYNTHETIC_WARNING, ""]
    if any(c.regenerated is not None and SUBSET_MARK in (c.regenerated.note or "") for c in comp.cells):
        lines += [SUBSET_WARNING, ""]
    if t is None:
        lines += [f"**Table {comp.id} is not in params/thesis_tables.yaml: nothing to compare with.**", ""]
    header = [t.row_header if t else "Row", "Column", "Thesis", "Regenerated", "Std", "Delta", "Kind", "Source",
              "Seeds", "Note"]
    rows = []
    for c in comp.cells:
        r = c.regenerated
        notes = (["ours"] if c.ours else []) + list(c.flags)
        if r is not None and r.source == "synthetic" and c.delta is not None:
            notes.append("not comparable")
        if r is not None and r.note:
            notes.append(r.note)
        unit = t.unit(c.column) if t else ""
        rows.append([c.row, c.column, _md_number(c.thesis, unit), _md_number(r.value if r else None, unit),
                     _md_number(r.std if r else None), _md_number(c.delta), r.kind if r else "",
                     r.source if r else "", r.seeds if r else "", ", ".join(notes)])
    lines.append(markdown_table(header, rows).rstrip("\n"))
    if t is not None and t.notes:
        lines += ["", f"Transcription notes: {t.notes}"]
    return "\n".join(lines) + "\n"


def _rel_links(root: Path, folder: str, suffixes: tuple[str, ...] | None = None) -> list[str]:
    base = root / folder
    if not base.is_dir():
        return []
    found = sorted(p for p in base.rglob("*") if p.is_file()
                   and not any(part.startswith(".") for part in p.relative_to(root).parts)
                   and (suffixes is None or p.suffix.lower() in suffixes))
    return [p.relative_to(root).as_posix() for p in found]


def _is_own_file(path: Path) -> bool:
    """Whether ``path`` was written by this module (so a later run may remove it when stale)."""
    try:
        with open(path, encoding="utf-8") as f:
            first = f.readline().rstrip("\n")
    except (OSError, UnicodeDecodeError):
        return False
    return first == MARKER if path.suffix == ".md" else first in (",".join(CELL_COLUMNS), ",".join(_OLD_CELL_COLUMNS),
                                                                  ",".join(thesis_findings.HEADER))


def headline(comparisons: list[TableComparison]) -> str:
    """One line that counts the thesis tables by what their regenerated cells are, e.g. "Thesis
    tables: 31 — experiments regenerated on real data: 2 (3.4, 7.3); on synthetic data: 1 (3.5);
    dataset counts regenerated: 2 (3.2, 7.2); method properties only: 2 (6.3, 6.5); not yet
    regenerated: 24". Groups that are empty and rarely so (partly real, synthetic counts) are left out."""
    thesis = [c for c in comparisons if c.table is not None]
    ids = {s: [c.id for c in thesis if c.status == s] for s in
           (STATUS_REAL, STATUS_SYNTHETIC, STATUS_PARTLY_REAL, STATUS_COUNTS, STATUS_COUNTS_SYNTHETIC,
            STATUS_PROPERTIES, STATUS_NONE)}

    def group(label, status, always=True):
        found = ids[status]
        if not found and not always:
            return []
        return [f"{label}: {len(found)}" + (f" ({', '.join(found)})" if found else "")]

    parts = (group("experiments regenerated on real data", STATUS_REAL)
             + group("on synthetic data", STATUS_SYNTHETIC)
             + group("partly on real data", STATUS_PARTLY_REAL, always=False)
             + group("dataset counts regenerated", STATUS_COUNTS)
             + group("dataset counts of synthetic stand-ins", STATUS_COUNTS_SYNTHETIC, always=False)
             + group("method properties only", STATUS_PROPERTIES)
             + [f"not yet regenerated: {len(ids[STATUS_NONE])}"])
    return f"Thesis tables: {len(thesis)} — " + "; ".join(parts)


FINDINGS_STEM = "findings"
FINDINGS_INTRO = ("Each statement of the thesis's results sections that orders table cells, checked on the thesis's "
                  "own numbers and on the regenerated ones (`thesis_lib.thesis.findings`). Gap = the lowest of the "
                  "cells said to be higher minus the highest of those said to be lower (positive: it holds). A note "
                  "says where the regenerated cells were trained for different numbers of epochs or the gap is "
                  "within the seeds' spread: there the ordering does not test the claim.")


def _findings_body(rows: list[list]) -> str:
    return f"{FINDINGS_INTRO}\n\n" + markdown_table(thesis_findings.HEADER, rows)


def findings_markdown(rows: list[list], profile: str, revision: str) -> str:
    """``tables/findings.md``: the lines of :func:`thesis_lib.thesis.findings.findings_table`."""
    return f"**The thesis's findings, checked** (profile: {profile}, revision: {revision})\n\n" + _findings_body(rows)


def report_markdown(comparisons: list[TableComparison], warnings: list[str], profile: str, root: Path,
                    revision: str, findings_rows: list[list] | None = None) -> str:
    out = [f"# Regenerated results compared with the thesis (profile `{profile}`)", "",
           f"- Profile: `{profile}`",
           f"- Git revision: `{revision}`",
           "- Thesis: R. Memmesheimer (2022), reference values transcribed in `params/thesis_tables.yaml`",
           f"- {headline(comparisons)}",
           "",
           "Delta = regenerated − thesis, in the table's units. Each cell is a *result* (an experiment trained "
           "or evaluated here), a *count* (a statistic of the dataset) or a *property* (a fixed function of the "
           "method, e.g. an image height); only results reproduce an experiment. Mean |delta| is taken over "
           "results on real data only: a number computed on synthetic data is never a reproduction, its delta "
           "is shown but not comparable.", "",
           "## Thesis tables", ""]
    header = ["Table", "Caption", "Status", "Cells regenerated / total", "Mean abs delta (real results)", "File",
              "Notebook"]
    rows = []
    for c in comparisons:
        caption = c.table.caption if c.table else "(not a thesis table)"
        cells = f"{c.n_regenerated_thesis_cells} / {c.n_thesis_cells}"
        extra = ([f"+{c.n_no_thesis_value} where the thesis prints none"] if c.n_no_thesis_value else []) + \
                ([f"+{c.n_not_in_thesis} {NOT_IN_THESIS}"] if c.n_not_in_thesis else [])
        if extra:
            cells += f" ({', '.join(extra)})"
        link = f"[{c.file_stem}.md](tables/{c.file_stem}.md)" if c.regenerated else "—"
        rows.append([c.id, caption, c.status, cells, _md_number(c.mean_abs_delta_real) or "—", link,
                     ", ".join(c.notebooks) or "—"])
    out += [markdown_table(header, rows).rstrip("\n"), "", "## Warnings", ""]
    out += [f"- {w}" for w in warnings] or ["None."]
    if findings_rows:
        out += ["", "## The thesis's findings", "", _findings_body(findings_rows).rstrip("\n"),
                "", f"CSV: [tables/{FINDINGS_STEM}.csv](tables/{FINDINGS_STEM}.csv)"]
    out += ["", "## Regenerated tables", ""]
    regenerated = [c for c in comparisons if c.regenerated]
    if not regenerated:
        out += ["None yet.", ""]
    for c in regenerated:
        out += [table_markdown_body(c, profile, heading="###"), f"CSV: [tables/{c.file_stem}.csv](tables/{c.file_stem}.csv)", ""]
    out += ["## Executed notebooks", ""]
    nbs = _rel_links(root, "notebooks", (".ipynb",))
    out += [f"- [{p}]({p})" + (" — **failed**" if p.endswith(".FAILED.ipynb") else "") for p in nbs] or ["None."]
    out += ["", "## Figures", ""]
    out += [f"- [{p}]({p})" for p in _rel_links(root, "figures", IMAGE_SUFFIXES)] or ["None."]
    own = {f"tables/{stem}{ext}" for stem in [c.file_stem for c in regenerated] + [FINDINGS_STEM]
           for ext in (".csv", ".md")}
    others = [p for p in _rel_links(root, "tables", (".md",)) if p not in own]
    out += ["", "## Other tables", ""]
    out += [f"- [{p}]({p})" for p in others] or ["None."]
    return "\n".join(out) + "\n"


def compare(profile: str, base: str | Path | None = None, tables_path: str | Path | None = None) -> Path:
    """Compare ``results/<profile>/regenerated/*.csv`` with the thesis; returns REPORT.md's path."""
    check_profile(profile)
    root = results_dir(profile, base)
    tables = load_tables(tables_path)
    regenerated, shard_warnings = pool_seed_shards(read_regenerated(root), root)
    comparisons, warnings = build_comparisons(tables, regenerated, profile)
    warnings = shard_warnings + warnings
    revision = git_revision()
    checks = thesis_findings.check_all(tables, regenerated, thesis_findings.epoch_budgets(root / "tables"))
    # nothing regenerated that a finding orders: no findings table
    findings_rows = thesis_findings.findings_table(checks) if any(c.gap is not None for c in checks) else []
    written = set()
    for comp in comparisons:
        if not comp.regenerated:
            continue
        # Not Path.with_suffix: "table_3.4" would lose its ".4".
        csv_path, md_path = (root / "tables" / f"{comp.file_stem}{ext}" for ext in (".csv", ".md"))
        atomic_write_bytes(csv_path, table_csv(comp).encode())
        atomic_write_bytes(md_path, (MARKER + "\n" + table_markdown_body(comp, profile)).encode())
        written |= {csv_path, md_path}
    # Tables no longer regenerated lose their old comparison files (only files this module wrote).
    for path in sorted((root / "tables").glob("table_*")) if (root / "tables").is_dir() else []:
        if path not in written and path.suffix in (".csv", ".md") and _is_own_file(path):
            path.unlink()
    findings_csv, findings_md = (root / "tables" / f"{FINDINGS_STEM}{ext}" for ext in (".csv", ".md"))
    if findings_rows:
        findings_csv.parent.mkdir(parents=True, exist_ok=True)
        atomic_write_bytes(findings_csv, _csv_text(thesis_findings.HEADER, findings_rows).encode())
        atomic_write_bytes(findings_md, (MARKER + "\n" + findings_markdown(findings_rows, profile, revision)).encode())
    else:
        for path in (findings_csv, findings_md):
            if path.is_file() and _is_own_file(path):
                path.unlink()
    report = root / "REPORT.md"
    atomic_write_bytes(report, report_markdown(comparisons, warnings, profile, root, revision, findings_rows).encode())
    return report


# -- command line -----------------------------------------------------------------------------

def configure(parser: argparse.ArgumentParser) -> None:
    parser.description = ("Compare the regenerated cells of a profile with the thesis tables: writes "
                          "results/<profile>/tables/table_<id>.csv/.md and results/<profile>/REPORT.md.")
    parser.add_argument("--profile", default="default", choices=PROFILES)
    parser.add_argument("--results-base", default=None, help="read and write results/<profile>/ under this folder")


def run(args: argparse.Namespace) -> int:
    try:
        report = compare(args.profile, base=args.results_base)
    except DatasetFormatError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    print(report)
    return 0


__all__ = ["compare", "build_comparisons", "read_regenerated", "headline", "RegeneratedCell", "TableComparison",
           "ComparedCell", "CELL_COLUMNS", "STATUS_REAL", "STATUS_SYNTHETIC", "STATUS_PARTLY_REAL", "STATUS_COUNTS",
           "STATUS_COUNTS_SYNTHETIC", "STATUS_PROPERTIES", "STATUS_NONE", "STATUS_UNKNOWN", "NOT_IN_THESIS",
           "UNIT_DIFFERS", "configure", "run"]
