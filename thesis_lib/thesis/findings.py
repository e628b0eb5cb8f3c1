"""The thesis's qualitative findings, each checked on the thesis's numbers and on ours.

A chapter's results sections say more than its tables: "positions and angles perform much
better than their time-derivatives" (§6.4.3), "variants with additional edges ... perform
generally worse than their not-connected counterparts" (§4.4.4). Each such statement that is an
ordering of table cells is a :class:`Finding`: every ``higher`` cell above every ``lower`` cell.
:func:`check` evaluates it twice, on the transcribed thesis values (``params/thesis_tables.yaml``;
a finding the thesis's own numbers do not bear out says so) and on the regenerated cells, and
flags what can make the regenerated ordering unreadable: synthetic data, cells trained for
different numbers of epochs (from the notebooks' run tables, :func:`epoch_budgets`), or a gap
smaller than the seeds' spread. The definitions are data; reading the results and rendering are
:func:`check` and :func:`findings_table` (used by :mod:`thesis_lib.thesis.compare`).
"""

from __future__ import annotations

import csv
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Mapping, Sequence

from .tables import ThesisTable


@dataclass(frozen=True)
class CellRef:
    """One cell of a thesis table, by the names of ``params/thesis_tables.yaml``."""

    table: str
    row: str
    column: str

    def key(self) -> tuple[str, str, str]:
        return self.table, self.row, self.column


@dataclass(frozen=True)
class Finding:
    """``claim`` (quoted from ``section``): min(higher) > max(lower)."""

    id: str
    section: str
    claim: str
    higher: tuple[CellRef, ...]
    lower: tuple[CellRef, ...]


def _cells(table: str, column: str, *rows: str) -> tuple[CellRef, ...]:
    return tuple(CellRef(table, r, column) for r in rows)


_ACC_34, _ACC_41, _VIDEO_63 = "Accuracy", "Acc", "nRM TSSI 3×RGB mAP_video"

FINDINGS: tuple[Finding, ...] = (
    Finding("3-dense-inertial", "§3.4.3 UTD-MHAD",
            "The dense representation improves over the sparse representation for the fusion and inertial experiments",
            _cells("3.4", _ACC_34, "Ours (Dense, Inertial)"), _cells("3.4", _ACC_34, "Ours (Sparse, Inertial)")),
    Finding("3-dense-fused", "§3.4.3 UTD-MHAD", "(as above, fused)",
            _cells("3.4", _ACC_34, "Ours (Dense, Fused)"), _cells("3.4", _ACC_34, "Ours (Sparse, Fused)")),
    Finding("3-fusion-not-positive", "§3.4.3 UTD-MHAD", "Fusion in our experiments did not have an overall positive effect",
            _cells("3.4", _ACC_34, "Ours (Dense, Skeleton)"), _cells("3.4", _ACC_34, "Ours (Dense, Fused)")),
    Finding("3-ais-inertial", "§3.4.3 UTD-MHAD",
            "for the experiments using only the inertial measurements the results were impacted negatively (augmentation)",
            _cells("3.4", _ACC_34, "Ours (Dense, Inertial)"), _cells("3.4", _ACC_34, "Ours (Dense, Inertial, AIS)")),
    Finding("4-spatial-imu", "§4.4.4",
            "all skeleton graphs with additional associated IMU nodes at each point in time improve the classification "
            "performance", _cells("4.1", _ACC_41, "Skeleton + IMU (Center)", "Skeleton + IMU (Wrist/Hip)",
                                  "Skeleton + IMU (Center + Add. Edges)", "Skeleton + IMU (Wrist/Hip + Add. Edges)"),
            _cells("4.1", _ACC_41, "Skeleton")),
    Finding("4-edges-center", "§4.4.4",
            "variants with additional edges between the newly added nodes perform generally worse than their "
            "not-connected counterparts", _cells("4.1", _ACC_41, "Skeleton + IMU (Center)"),
            _cells("4.1", _ACC_41, "Skeleton + IMU (Center + Add. Edges)")),
    Finding("4-edges-wrist", "§4.4.4", "(as above, Wrist/Hip)", _cells("4.1", _ACC_41, "Skeleton + IMU (Wrist/Hip)"),
            _cells("4.1", _ACC_41, "Skeleton + IMU (Wrist/Hip + Add. Edges)")),
    Finding("4-channel", "§4.4.4",
            "the only experiment that does not surpass the skeleton-based approach is ... fusion at channel dimension",
            _cells("4.1", _ACC_41, "Skeleton"), _cells("4.1", _ACC_41, "Skeleton + IMU (Channel Fusion)")),
    Finding("5-more-classes-skeleton", "§5.5",
            "our experiments applied to skeleton sequences benefited from more auxiliary classes",
            _cells("5.3", "Skl.", "23 train / 4 val"), _cells("5.3", "Skl.", "3 train / 24 val")),
    Finding("5-inertial-to-skeleton", "§5.4.3 UTD-MHAD Inter-Modal",
            "inertial to skeleton performs by a large margin better than the reverse direction",
            _cells("5.5", "Accuracy", "Inertial -> Skeleton (Dense)"), _cells("5.5", "Accuracy", "Skeleton -> Inertial (Dense)")),
    Finding("6-tssi-nrm", "§6.4.3", "for the TSSI joint order, the nRM normalization yields the highest scores",
            _cells("6.2", "3×RGB mAP_video", "TSSI, nRM"),
            _cells("6.2", "3×RGB mAP_video", "TSSI, nP", "Kinect v2, raw values", "Kinect v2, nP", "Kinect v2, nPM",
                   "Kinect v2, nRM")),
    Finding("6-derivatives", "§6.4.3", "Positions and angles perform much better than their time-derivatives",
            _cells("6.3", _VIDEO_63, "p"), _cells("6.3", _VIDEO_63, "v")),
    Finding("6-angle-derivatives", "§6.4.3", "(as above, angles)", _cells("6.3", _VIDEO_63, "a"),
            _cells("6.3", _VIDEO_63, "A")),
    Finding("6-pva-best", "§6.4.3", "Combining the positional data with velocities and angles achieves the best results",
            _cells("6.3", _VIDEO_63, "pva"), _cells("6.3", _VIDEO_63, "p", "v", "a", "A", "pv", "pvaA")),
    Finding("6-two-skeletons", "§6.4.3", "2×pa both surpasses all previous representations",
            _cells("6.4", "mAP_video", "2×pa both"),
            _cells("6.4", "mAP_video", "4×pa", "hybrid") + _cells("6.3", _VIDEO_63, "pva", "pvaA", "pv", "p")),
)

HEADER = ("finding", "section", "claim", "thesis gap", "in the thesis", "our gap", "here", "data", "note")


@dataclass(frozen=True)
class Check:
    """One finding on both sets of numbers. A gap is min(higher) - max(lower); positive: it holds."""

    finding: Finding
    thesis_gap: float | None
    gap: float | None
    sources: tuple[str, ...]
    notes: tuple[str, ...]

    @staticmethod
    def verdict(gap: float | None) -> str:
        return "not regenerated" if gap is None else ("holds" if gap > 0 else "does not hold")

    def row(self) -> list:
        f = self.finding
        num = (lambda x: "" if x is None else round(x, 1))
        return [f.id, f.section, f.claim, num(self.thesis_gap), self.verdict(self.thesis_gap), num(self.gap),
                self.verdict(self.gap), "/".join(self.sources), "; ".join(self.notes)]


def _gap(higher: Sequence[float | None], lower: Sequence[float | None]) -> float | None:
    if any(v is None for v in (*higher, *lower)):
        return None
    return min(higher) - max(lower)


def epoch_budgets(tables_dir: Path) -> dict[tuple[str, str | None, str], int]:
    """``(notebook, table or None, row) -> epochs`` from every run table under ``tables_dir``: a
    ``.csv`` with ``row`` and ``epochs`` columns whose ``.md`` twin names the notebook in its first
    line's metadata comment (:meth:`thesis_lib.outputs.Outputs.table`)."""
    budgets = {}
    for path in sorted(tables_dir.glob("*.csv")) if tables_dir.is_dir() else []:
        md = path.with_name(path.name[:-4] + ".md")
        if not md.is_file():
            continue
        first = md.read_text(encoding="utf-8").split("\n", 1)[0]
        if not (first.startswith("<!--") and first.endswith("-->")):
            continue
        try:
            notebook = json.loads(first[4:-3]).get("notebook")
        except json.JSONDecodeError:
            continue
        with open(path, newline="", encoding="utf-8") as f:
            reader = csv.DictReader(f)
            if not notebook or not {"row", "epochs"} <= set(reader.fieldnames or ()):
                continue
            for rec in reader:
                try:
                    budgets[(notebook, rec.get("table"), rec["row"])] = int(float(rec["epochs"]))
                except (TypeError, ValueError):
                    continue
    return budgets


def check(finding: Finding, thesis: Mapping[str, ThesisTable], regenerated: Mapping[tuple[str, str, str], object],
          budgets: Mapping[tuple[str, str | None, str], int] | None = None) -> Check:
    """``regenerated``: ``(table, row, column) -> cell`` with ``value``, ``std``, ``source``,
    ``notebook_names`` (a :class:`thesis_lib.thesis.compare.RegeneratedCell`)."""
    refs = finding.higher + finding.lower

    def thesis_value(ref):
        t = thesis.get(ref.table)
        return t.cell(ref.row, ref.column) if t is not None and t.has_cell(ref.row, ref.column) else None

    def ours(ref):
        c = regenerated.get(ref.key())
        return None if c is None else c.value

    thesis_gap = _gap([thesis_value(r) for r in finding.higher], [thesis_value(r) for r in finding.lower])
    gap = _gap([ours(r) for r in finding.higher], [ours(r) for r in finding.lower])
    cells = [regenerated[r.key()] for r in refs if r.key() in regenerated]
    sources = tuple(sorted({c.source for c in cells}))
    notes = []
    if "synthetic" in sources:
        notes.append("synthetic cells: not a reproduction")
    if budgets is not None and cells:
        epochs = {}
        for r in refs:
            c = regenerated.get(r.key())
            if c is None:
                continue
            # pooled seed shards: the parts share the row's budget, the first part found gives it
            e = next((budgets[k] for nb in c.notebook_names for k in ((nb, r.table, r.row), (nb, None, r.row))
                      if k in budgets), None)
            if e is not None:
                epochs[r.row] = e
        if len(set(epochs.values())) > 1:
            groups = {e: [row for row, x in epochs.items() if x == e] for e in sorted(set(epochs.values()), reverse=True)}
            notes.append("unequal training: " + "; ".join(f"{e} epochs {', '.join(rows)}" for e, rows in groups.items()))
    if gap is not None:
        # the two cells that decide the gap, and their seeds' spread
        hi = min(finding.higher, key=lambda r: regenerated[r.key()].value)
        lo = max(finding.lower, key=lambda r: regenerated[r.key()].value)
        stds = [regenerated[r.key()].std for r in (hi, lo)]
        if all(s is not None and s > 0 for s in stds):
            spread = math.hypot(*stds)
            if abs(gap) < spread:
                notes.append(f"gap within the seeds' spread (±{spread:.1f})")
    return Check(finding, thesis_gap, gap, sources, tuple(notes))


def check_all(thesis: Mapping[str, ThesisTable], regenerated: Iterable, budgets=None,
              findings: Sequence[Finding] = FINDINGS) -> list[Check]:
    """Every finding against ``regenerated`` (an iterable of cells with ``table``, ``row``, ``column``)."""
    by_key = {(c.table, c.row, c.column): c for c in regenerated if getattr(c, "kind", "result") == "result"}
    return [check(f, thesis, by_key, budgets) for f in findings]


def findings_table(checks: Sequence[Check]) -> list[list]:
    """One line per check, for :data:`HEADER`."""
    return [c.row() for c in checks]


__all__ = ["CellRef", "Finding", "FINDINGS", "Check", "HEADER", "check", "check_all", "epoch_budgets",
           "findings_table"]
