"""Chapter 4: Fusion-GCN on UTD-MHAD, cross-subject (Tables 4.1-4.3, §4.4.4).

One *row* of Table 4.1 is a modality combination fused into the skeleton graph of a
single-stream AGCN (§4.4.2). This module knows the rows of Tables 4.1 and 4.2 as
:class:`FusionRow` specs; those whose data is on this machine (skeleton and inertial of
UTD-MHAD, the six rows of :data:`thesis_lib.models.fusion.VARIANTS`) are run by
:func:`run_table`: graph inputs (:class:`Preprocessing`, :mod:`thesis_lib.representations.graph_input`),
one :func:`~thesis_lib.training.graph.fit_and_test` per seed, mean and std in %. The RGB rows
of Table 4.1 and every MMAct row of Table 4.2 are specs whose cells are not regenerated, with
the reason (:func:`not_regenerated`), so that their data paths can be wired in later.

A run longer than a session is split into parts (``params/default/03_fusion_gcn.yaml``), one
training run each: a part saves its runs (:func:`runs_document`, the test labels and predictions
of each seed with its metrics), and a pooling part reads them back (:func:`load_runs`) and writes
the table over all seeds, as if one run had trained them.

Besides the thesis cells: the parameter counts of §4.4.4 (:func:`parameter_rows`), the classes
most improved by fusion (:func:`improved_classes`, the UTD-MHAD analogue of Table 4.3, which
the thesis gives for MMAct), confusion matrices (:func:`confusion_figures`), and the short
preprocessing probe, each training subject held out once (:func:`probe_preprocessing`).

Selection never sees the test split: the final epoch (thesis §4.4: "the final epoch of the
trained model"), or the best validation accuracy on training subjects held out per seed.
"""

from __future__ import annotations

import dataclasses
import json
import time
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

from ..metrics.classification import per_class_accuracy
from ..training.classification import RunResult, mean_std
from .base import Cell, RowSpec, percent
from .signal_images import Prepared, RowResult, confusion_figure, prepare
from .signal_images import vs_thesis as rows_vs_thesis

__all__ = ["FusionRow", "Preprocessing", "TABLE_4_1_ROWS", "TABLE_4_2_ROWS", "REGENERABLE_4_1", "HEADLINE_ROWS",
           "THESIS_PARAMETERS", "CONFUSION_FIGURES", "prepare", "Prepared", "RowResult", "row_inputs", "run_row",
           "run_table", "train_config", "cells", "not_regenerated", "NOT_REGENERATED_HEADER", "parameter_count",
           "parameter_rows", "PARAMETER_HEADER", "per_class", "improved_classes", "IMPROVED_HEADER",
           "confusion_figures", "probe_preprocessing", "probe_winner", "subject_folds", "PROBE_HEADER",
           "detail_rows", "DETAIL_HEADER", "vs_thesis", "seeds_for", "runs_document", "load_runs",
           "runs_file"]


@dataclass(frozen=True)
class FusionRow(RowSpec):
    """One "ours" row of Table 4.1 or 4.2.

    ``variant`` names a :data:`~thesis_lib.models.fusion.VARIANTS` entry where the row is a
    skeleton/IMU fusion this project builds; ``missing`` says why a row is not regenerated
    (its data or model is not here), empty where it is.
    """

    dataset: str = "utd_mhad"
    modalities: tuple[str, ...] = ("skeleton",)
    variant: str | None = None
    missing: str = ""

    @property
    def regenerable(self) -> bool:
        return self.variant is not None and not self.missing


_NO_RGB = "no UTD-MHAD RGB videos under the data root (Skeleton/ and Inertial/ only); RGB fusion not wired yet"
_NO_MMACT = "MMAct (and its OpenPose skeletons) is not on this machine; no reader wired yet"


def _rgb(row: str, modalities: tuple[str, ...]) -> FusionRow:
    return FusionRow("4.1", row, "utd_mhad", modalities, None, _NO_RGB)


#: Table 4.1 "ours" rows in the thesis's order. Gimme Signals [MTP20a] is the Chapter-3 method,
#: regenerated as Table 3.4 "Ours (Sparse, Skeleton, AIS)" by notebook 02, so it is not listed.
TABLE_4_1_ROWS: tuple[FusionRow, ...] = (
    FusionRow("4.1", "Skeleton", variant="Skeleton"),
    _rgb("RGB Patch Features R-18", ("rgb",)),
    _rgb("RGB Encoder R-18", ("rgb",)),
    _rgb("R(2+1)D", ("rgb",)),
    _rgb("Skeleton + RGB Encoder R(2+1)D", ("skeleton", "rgb")),
    _rgb("Skeleton + RGB Encoder R-18", ("skeleton", "rgb")),
    _rgb("Skeleton + RGB Patch Features R-18", ("skeleton", "rgb")),
    _rgb("Skeleton + RGB Patch Features R-18 (no MLP)", ("skeleton", "rgb")),
    *(FusionRow("4.1", row, modalities=("skeleton", "inertial"), variant=row) for row in (
        "Skeleton + IMU (Center)", "Skeleton + IMU (Wrist/Hip)", "Skeleton + IMU (Center + Add. Edges)",
        "Skeleton + IMU (Wrist/Hip + Add. Edges)", "Skeleton + IMU (Channel Fusion)")),
    _rgb("Skeleton + IMU + RGB Patch Features R-18", ("skeleton", "inertial", "rgb")),
    _rgb("Skeleton + IMU + RGB Encoder R-18", ("skeleton", "inertial", "rgb")),
    _rgb("Skeleton + IMU + RGB Encoder R(2+1)D", ("skeleton", "inertial", "rgb")),
)

#: Table 4.2 (MMAct, cross-subject): Skl = OpenPose skeleton, Acc(W/P) = watch/phone accelerometer.
TABLE_4_2_ROWS: tuple[FusionRow, ...] = tuple(
    FusionRow("4.2", row, "mmact", mods, None, _NO_MMACT) for row, mods in (
        ("Skl", ("skeleton",)),
        ("Skl+Acc(W+P)+Gyo+Ori", ("skeleton", "acc_watch", "acc_phone", "gyroscope", "orientation")),
        ("Skl+Acc(W+P)+Gyo+Ori (Add. Edges)", ("skeleton", "acc_watch", "acc_phone", "gyroscope", "orientation")),
        ("Skl+Acc(W)", ("skeleton", "acc_watch")),
        ("Skl+Acc(P)", ("skeleton", "acc_phone")),
        ("Skl+Gyo", ("skeleton", "gyroscope")),
        ("Skl+Ori", ("skeleton", "orientation")),
        ("Skl+Acc(W+P)", ("skeleton", "acc_watch", "acc_phone"))))

#: The rows this project regenerates, by name.
REGENERABLE_4_1: dict[str, FusionRow] = {s.row: s for s in TABLE_4_1_ROWS if s.regenerable}
#: The rows the chapter's claims rest on (+2.1 % by fusion, §4.4.4): more seeds where the budget is short.
HEADLINE_ROWS = ("Skeleton", "Skeleton + IMU (Center)")
#: §4.4.4: "the basis Skeleton model has 3.454.099 parameters ... Skeleton+IMU(Center) 3.456.631".
THESIS_PARAMETERS = {"Skeleton": 3_454_099, "Skeleton + IMU (Center)": 3_456_631}
#: Confusion matrices shown (the thesis shows none for UTD-MHAD; §4.4.5 compares these two).
CONFUSION_FIGURES = (("Skeleton", "fig4_utd_mhad_skeleton"), ("Skeleton + IMU (Center)", "fig4_utd_mhad_skeleton_imu_center"))


def seeds_for(row: str, seeds: Sequence[int], other_seeds: Sequence[int]) -> list[int]:
    """The headline rows run ``seeds``, the other rows ``other_seeds`` (budget plan of the profile)."""
    return list(seeds if row in HEADLINE_ROWS else other_seeds)


# -- inputs ----------------------------------------------------------------------------------

@dataclass(frozen=True)
class Preprocessing:
    """The graph-input options (see :mod:`thesis_lib.representations.graph_input` for each)."""

    frames: int = 128
    pad: str = "loop"
    imu_pad: str = "zero"
    imu_scale: str = "raw"
    centre: bool = True
    rotate: bool = True

    def describe(self) -> str:
        return (f"T = {self.frames}, skeleton pad {self.pad}, IMU pad {self.imu_pad}, IMU {self.imu_scale}, "
                f"centre {'on' if self.centre else 'off'}, rotate {'on' if self.rotate else 'off'}")


def row_inputs(prepared: Prepared, variant: str, prep: Preprocessing, fit_idx: np.ndarray | None = None) -> np.ndarray:
    """``N x C x T x V x M`` inputs of every prepared record for one Table 4.1 variant.

    With ``imu_scale == "standardise"`` the IMU statistics come from the records in ``fit_idx``
    (the training part actually fitted; default ``prepared.train``), never from the test part.
    """
    from ..models.fusion import VARIANTS
    from ..representations.graph_input import imu_statistics, stack_graph_inputs

    v = VARIANTS[variant]
    stats = None
    if v.uses_imu and prep.imu_scale == "standardise":
        idx = prepared.train if fit_idx is None else fit_idx
        stats = imu_statistics(prepared.records[int(i)]["inertial"] for i in idx)
    pairs = [(r["skeleton"], r["inertial"] if v.uses_imu else None) for r in prepared.records]
    return stack_graph_inputs(pairs, variant=v, frames=prep.frames, pad=prep.pad, imu_pad=prep.imu_pad,
                              imu_scale=prep.imu_scale, imu_stats=stats, centre=prep.centre, rotate=prep.rotate)


# -- training --------------------------------------------------------------------------------

def train_config(*, epochs: int | None = None, restart_epochs: int | None = None, **fields):
    """A :class:`~thesis_lib.training.graph.GraphTrainConfig`: ``epochs=None`` is the thesis's 60
    epochs with restarts every 20; an int keeps the schedule's shape (three cosine cycles,
    :meth:`GraphTrainConfig.scaled`) unless ``restart_epochs`` is given."""
    from ..training.graph import GraphTrainConfig

    base = GraphTrainConfig(**fields)
    cfg = base if epochs is None else base.scaled(int(epochs))
    return cfg if restart_epochs is None else dataclasses.replace(cfg, restart_epochs=int(restart_epochs))


def _carve(prepared: Prepared, fraction: float) -> Callable[[int], tuple[np.ndarray, np.ndarray]]:
    """Per seed: (fit, validation) from the training part, by whole subjects where there are several."""
    from ..data.splits import holdout

    groups = prepared.groups
    by = "group" if groups is not None and len(np.unique(groups[prepared.train])) > 1 else "stratified"
    return lambda seed: holdout(prepared.train, prepared.labels, fraction=fraction, seed=seed, by=by, groups=groups)


def run_row(prepared: Prepared, spec: FusionRow, prep: Preprocessing, config, *, seeds: Sequence[int],
            log_dir: str | Path | None = None, channels: Sequence[int] | None = None,
            val_fraction: float = 0.25) -> RowResult:
    """Train and test one Table 4.1 row once per seed on ``prepared`` (train part -> test part)."""
    from ..models.fusion import fusion_gcn
    from ..training.graph import GraphDataModule, fit_and_test

    if not spec.regenerable:
        raise ValueError(f"row {spec.row!r} is not regenerated here: {spec.missing}")
    t0 = time.perf_counter()
    carve = _carve(prepared, val_fraction) if config.selection == "val" else None
    kwargs = {} if channels is None else {"channels": tuple(channels)}
    slug = "".join(c if c.isalnum() else "_" for c in spec.row).strip("_")
    inputs, runs = None, []
    for seed in seeds:
        fit_idx, val_idx = carve(seed) if carve else (prepared.train, np.array([], dtype=np.int64))
        if inputs is None or (carve and prep.imu_scale == "standardise"):
            inputs = row_inputs(prepared, spec.variant, prep, fit_idx)
        dm = GraphDataModule(inputs, prepared.labels, fit_idx, val_idx, prepared.test, batch_size=config.batch_size,
                             num_workers=config.num_workers, class_names=prepared.class_names)
        cfg = dataclasses.replace(config, seed=int(seed))
        runs.append(fit_and_test(dm, lambda: fusion_gcn(prepared.num_classes, spec.variant, **kwargs), cfg,
                                 log_dir=log_dir, run_name=f"{slug}/seed{seed}", num_classes=prepared.num_classes))
    return _row_result(spec.row, runs, time.perf_counter() - t0)


def _row_result(row: str, runs: Sequence[RunResult], seconds: float) -> RowResult:
    """Mean and sample std over the runs of one row."""
    stats = {k: mean_std([r.metrics[k] for r in runs]) for k in runs[0].metrics}
    return RowResult(row, {k: v[0] for k, v in stats.items()}, {k: v[1] for k, v in stats.items()}, list(runs),
                     seconds)


def run_table(prepared: Prepared, specs: Sequence[FusionRow], prep: Preprocessing, config, *,
              seeds: Callable[[str], Sequence[int]] | Sequence[int], log_dir: str | Path | None = None,
              channels: Sequence[int] | None = None, val_fraction: float = 0.25,
              desc: str = "Table 4.1") -> dict[str, RowResult]:
    """:func:`run_row` for every regenerable spec; ``seeds`` a list or ``row -> seeds``.

    Progress goes to the terminal of whoever runs the notebook (:mod:`thesis_lib.progress`).
    """
    from ..progress import steps, terminal

    results: dict[str, RowResult] = {}
    todo = [s for s in specs if s.regenerable]
    for spec in steps(todo, desc, label=lambda s: s.row) if todo else ():  # no progress line for nothing
        row_seeds = seeds(spec.row) if callable(seeds) else seeds
        res = run_row(prepared, spec, prep, config, seeds=row_seeds, log_dir=log_dir, channels=channels,
                      val_fraction=val_fraction)
        results[spec.row] = res
        terminal(f"  Table 4.1 {spec.row}: accuracy {percent(res.metrics_mean['accuracy']):.1f} ± "
                 f"{percent(res.metrics_std['accuracy']):.1f} ({len(res.runs)} seeds, {res.seconds:.0f} s, "
                 f"{prepared.source})")
    return results


# -- runs saved by one part, pooled by another ---------------------------------------------------

RUNS_FORMAT = 1  # bump when the document's fields change: an older file is refused, not misread


def runs_file(root: str | Path, part: str) -> Path:
    """Where part ``part`` of notebook 03 saves its runs (``Outputs.json("4.1_runs_<part>")``)."""
    return Path(root) / "json" / f"4.1_runs_{part}.json"


def runs_document(results: dict[str, RowResult], seeds: Callable[[str], Sequence[int]], source: str) -> dict:
    """What a part saves of its runs, for a pooling part: per row and seed the test labels and
    predictions (the argmax of the scores), the confusion matrix, the metrics and how the run was
    selected. The scores themselves are left out (27 floats a sample); the metrics they gave are kept."""
    rows = {}
    for row, res in results.items():
        row_seeds = [int(s) for s in seeds(row)]
        if len(row_seeds) != len(res.runs):
            raise ValueError(f"row {row!r}: {len(res.runs)} runs but seeds {row_seeds}")
        rows[row] = {"seconds": round(res.seconds, 1), "runs": [
            {"seed": seed, "metrics": {k: float(v) for k, v in r.metrics.items()},
             "labels": np.asarray(r.labels).astype(int).tolist(),
             "predictions": np.asarray(r.scores).argmax(axis=1).astype(int).tolist(),
             "indices": np.asarray(r.indices).astype(int).tolist(),
             "confusion": np.asarray(r.confusion).astype(int).tolist(),
             "selection": r.selection, "selected_epoch": int(r.selected_epoch),
             "epochs_trained": int(r.epochs_trained), "init": r.init, "fit_seconds": round(float(r.fit_seconds), 1),
             "precision": r.precision}
            for seed, r in zip(row_seeds, res.runs)]}
    return {"format": RUNS_FORMAT, "source": source, "rows": rows}


def _run_from(doc: dict, num_classes: int) -> RunResult:
    # The saved predictions stand in for the scores as one-hot rows: every argmax-based metric
    # (accuracy, per-class recall, confusion) is as the run computed it; top-5 comes from its metrics.
    predictions = np.asarray(doc["predictions"], dtype=np.int64)
    scores = np.zeros((len(predictions), num_classes), dtype=np.float32)
    scores[np.arange(len(predictions)), predictions] = 1.0
    return RunResult(metrics=dict(doc["metrics"]), confusion=np.asarray(doc["confusion"], dtype=np.int64),
                     labels=np.asarray(doc["labels"], dtype=np.int64), scores=scores,
                     indices=np.asarray(doc["indices"], dtype=np.int64), selection=doc["selection"],
                     selected_epoch=doc["selected_epoch"], epochs_trained=doc["epochs_trained"], init=doc["init"],
                     log_dir="", fit_seconds=doc["fit_seconds"], precision=doc["precision"])


def load_runs(root: str | Path, parts: Sequence[str], num_classes: int, *, rows: Sequence[str],
              seeds: Callable[[str], Sequence[int]], source: str | None = None) -> tuple[dict[str, RowResult], str]:
    """The runs that ``parts`` saved (:func:`runs_document`), pooled per row in the order of
    ``rows``, and their common data source.

    Refused, naming the file: a part that saved nothing (it has not run), a file of another format,
    parts of different data sources (or another than ``source``, where given), a seed run twice for
    one row, and a row whose pooled seeds are not ``seeds(row)`` (the pooling part's parameters and
    its parts' disagree).
    """
    pooled: dict[str, list[tuple[int, RunResult]]] = {}
    seconds: dict[str, float] = {}
    sources = {}
    for part in parts:
        path = runs_file(root, part)
        try:
            doc = json.loads(path.read_text(encoding="utf-8"))["data"]
        except FileNotFoundError:
            raise FileNotFoundError(f"{path}: part {part!r} has saved no runs; run it first "
                                    f"(python -m thesis_lib regenerate --only 03.{part})") from None
        except (ValueError, KeyError, TypeError) as e:
            raise ValueError(f"{path}: not a runs document ({e})") from None
        if not isinstance(doc, dict) or doc.get("format") != RUNS_FORMAT:
            raise ValueError(f"{path}: runs document of format {doc.get('format') if isinstance(doc, dict) else None}"
                             f", expected {RUNS_FORMAT}; rerun part {part!r}")
        sources[part] = doc["source"]
        for row, entry in doc["rows"].items():
            for run in entry["runs"]:
                if run["seed"] in {s for s, _ in pooled.get(row, [])}:
                    raise ValueError(f"{path}: row {row!r} seed {run['seed']} was saved by an earlier part too")
                pooled.setdefault(row, []).append((run["seed"], _run_from(run, num_classes)))
            seconds[row] = seconds.get(row, 0.0) + float(entry["seconds"])
    if len(set(sources.values()) | ({source} if source and sources else set())) > 1:
        raise ValueError(f"the pooled parts ran on different data: {sources}" + (f", this part on {source}" if source else ""))
    results = {}
    for row in rows:
        got, want = sorted(s for s, _ in pooled.get(row, [])), sorted(int(s) for s in seeds(row))
        if got != want:
            raise ValueError(f"row {row!r}: the parts {list(parts)} saved seeds {got}, the parameters ask for {want}")
        runs = [r for _, r in sorted(pooled[row], key=lambda sr: sr[0])]
        results[row] = _row_result(row, runs, seconds[row])
    extra = sorted(set(pooled) - set(rows))
    if extra:
        raise ValueError(f"the parts {list(parts)} saved rows {extra} that `rows` does not list")
    return results, next(iter(sources.values()), "synthetic")


# -- thesis cells and extra tables ------------------------------------------------------------

def cells(results: dict[str, RowResult], source: str, table: str = "4.1", column: str = "Acc") -> list[Cell]:
    """Table 4.1 cells (kind ``result``, top-1 accuracy in %), mean and std over seeds."""
    return [Cell(table, row, column, percent(r.metrics_mean["accuracy"]), kind="result", unit="%", source=source,
                 std=percent(r.metrics_std["accuracy"]), seeds=len(r.runs), note=r.selection)
            for row, r in results.items()]


NOT_REGENERATED_HEADER = ("table", "row", "modalities", "thesis", "why not regenerated")


def not_regenerated(specs: Sequence[FusionRow], thesis_tables: dict | None = None,
                    column: dict[str, str] | None = None) -> list[list]:
    """One line per spec that is not run here, with its thesis value and the reason."""
    column = column or {"4.1": "Acc", "4.2": "Acc"}
    rows = []
    for s in specs:
        if s.regenerable:
            continue
        printed = thesis_tables[s.table].cell(s.row, column[s.table]) if thesis_tables else None
        rows.append([s.table, s.row, " + ".join(s.modalities), printed, s.missing])
    return rows


def parameter_count(variant: str, num_classes: int = 27, channels: Sequence[int] | None = None) -> int:
    """Trainable parameters of the Fusion-GCN model of one Table 4.1 variant."""
    from ..models.fusion import fusion_gcn

    kwargs = {} if channels is None else {"channels": tuple(channels)}
    return int(sum(p.numel() for p in fusion_gcn(num_classes, variant, **kwargs).parameters()))


PARAMETER_HEADER = ("row", "thesis", "ours (thesis width)", "difference", "ours (as trained)")


def parameter_rows(num_classes: int = 27, channels: Sequence[int] | None = None) -> list[list]:
    """§4.4.4's parameter counts beside ours: the thesis architecture, and the one trained here."""
    rows = []
    for row, printed in THESIS_PARAMETERS.items():
        ours = parameter_count(row, num_classes)
        trained = ours if channels is None else parameter_count(row, num_classes, channels)
        rows.append([row, printed, ours, ours - printed, trained])
    return rows


def per_class(result: RowResult, num_classes: int) -> np.ndarray:
    """Per-class test accuracy (recall) of a row in %, averaged over its seeds."""
    accs = np.stack([per_class_accuracy(r.labels, r.scores, num_classes) for r in result.runs])
    with warnings.catch_warnings():  # a class absent from the test split stays NaN
        warnings.simplefilter("ignore", RuntimeWarning)
        return 100.0 * np.nanmean(accs, axis=0)


IMPROVED_HEADER = ("class", "Skeleton", "Skeleton + IMU (Center)", "difference")


def improved_classes(base: np.ndarray, fused: np.ndarray, class_names: Sequence[str], top: int = 5, *,
                     least: bool = False) -> list[list]:
    """Table 4.3's analogue: the ``top`` classes with the largest gain ``fused - base`` (in %),
    or with ``least`` the smallest gains (the largest losses) first.

    Ties are broken by the class order; classes absent from the test split (NaN) are left out.
    """
    base, fused = np.asarray(base, dtype=np.float64), np.asarray(fused, dtype=np.float64)
    if base.shape != fused.shape or len(base) != len(class_names):
        raise ValueError("per-class accuracies and class names must have the same length")
    gain = fused - base
    order = [int(i) for i in np.argsort(gain if least else -gain, kind="stable") if np.isfinite(gain[i])]
    return [[class_names[i], round(float(base[i]), 2), round(float(fused[i]), 2), round(float(gain[i]), 2)]
            for i in order[:top]]


def confusion_figures(results: dict[str, RowResult], prepared: Prepared):
    """``(name, caption, figure)`` of the headline rows' confusion matrices, summed over seeds."""
    out = []
    for row, name in CONFUSION_FIGURES:
        if row in results:
            runs = results[row].runs
            cm = np.sum([r.confusion for r in runs], axis=0)
            title = f"UTD-MHAD {row} ({prepared.source}, {len(runs)} seed{'s' if len(runs) > 1 else ''})"
            out.append((name, f"Confusion matrix, UTD-MHAD cross-subject, {row}",
                        confusion_figure(cm, prepared.class_names, title)))
    return out


DETAIL_HEADER = ("row", "accuracy", "std", "mpcA", "top5", "f1_macro", "seeds", "selection", "epochs", "frames",
                 "precision", "seconds")


def detail_rows(results: dict[str, RowResult], prep: Preprocessing) -> list[list]:
    """Per-row details (percent): selection rule, schedule length, input length, precision, time."""
    rows = []
    for row, res in results.items():
        m, s, r0 = res.metrics_mean, res.metrics_std, res.runs[0]
        rows.append([row, round(percent(m["accuracy"]), 2), round(percent(s["accuracy"]), 2),
                     round(percent(m["mpcA"]), 2), round(percent(m.get("top5", float("nan"))), 2),
                     round(percent(m["f1_macro"]), 2), len(res.runs), res.selection, r0.epochs_trained, prep.frames,
                     r0.precision, round(res.seconds, 1)])
    return rows


def vs_thesis(results: dict[str, RowResult], thesis_table, column: str = "Acc") -> list[list]:
    """``[row, thesis, regenerated, std, delta, seeds, selection]`` (%) as in Chapter 3, plus the
    fusion gain line (Skeleton + IMU (Center) minus Skeleton, ours against the thesis's)."""
    rows = rows_vs_thesis(results, thesis_table, column)
    if all(h in results for h in HEADLINE_ROWS):
        a, b = (percent(results[h].metrics_mean["accuracy"]) for h in HEADLINE_ROWS)
        pa, pb = (thesis_table.cell(h, column) for h in HEADLINE_ROWS)
        rows.append(["fusion gain (Center - Skeleton)", round(pb - pa, 1), round(b - a, 1), None,
                     round((b - a) - (pb - pa), 1), None, ""])
    return rows


# -- the preprocessing probe ------------------------------------------------------------------

PROBE_HEADER = ("setting", "IMU pad", "IMU scale", "val accuracy", "std", "per fold", "val subjects", "fit samples",
                "val samples", "epochs", "frames", "s / epoch")


def subject_folds(prepared: Prepared, folds: int | None = None, *, val_fraction: float = 0.25,
                  seed: int = 0) -> list[tuple[np.ndarray, np.ndarray]]:
    """(fit, validation) pairs from the training part: each of the first ``folds`` training subjects
    (sorted; ``None``: all of them) held out once, the others fitted, so a choice rests on every
    training subject rather than on one. Without subject ids (or with one subject) a single
    stratified carve of ``val_fraction``."""
    groups = prepared.groups
    train_groups = np.unique(groups[prepared.train]) if groups is not None else np.array([])
    if len(train_groups) < 2:
        return [_carve(prepared, val_fraction)(seed)]
    chosen = train_groups if folds is None else train_groups[:int(folds)]
    g = groups[prepared.train]
    return [(np.sort(prepared.train[g != s]), np.sort(prepared.train[g == s])) for s in chosen]


def probe_preprocessing(prepared: Prepared, settings: dict[str, Preprocessing], config, *,
                        variant: str = "Skeleton + IMU (Center)", folds: int | None = None,
                        val_fraction: float = 0.25, seed: int = 0,
                        channels: Sequence[int] | None = None) -> list[list]:
    """Each preprocessing setting trained on training subjects and scored on held-out *training*
    subjects (the test split is not touched), once per fold of :func:`subject_folds`: one line per
    setting for :data:`PROBE_HEADER`, the mean and std over folds and each fold's accuracy."""
    from ..models.fusion import fusion_gcn
    from ..progress import steps
    from ..training.graph import GraphDataModule, fit_and_test

    splits = subject_folds(prepared, folds, val_fraction=val_fraction, seed=seed)
    kwargs = {} if channels is None else {"channels": tuple(channels)}
    cfg = dataclasses.replace(config, seed=int(seed), selection="last")
    scores: dict[str, list[float]] = {name: [] for name in settings}
    seconds: dict[str, list[float]] = {name: [] for name in settings}
    for name, k in steps([(n, k) for n in settings for k in range(len(splits))], "preprocessing probe",
                         label=lambda nk: f"{nk[0]}, fold {nk[1] + 1}/{len(splits)}"):
        prep, (fit_idx, val_idx) = settings[name], splits[k]
        inputs = row_inputs(prepared, variant, prep, fit_idx)
        # The validation subjects take the test role here; selection stays the final epoch.
        dm = GraphDataModule(inputs, prepared.labels, fit_idx, [], val_idx, batch_size=cfg.batch_size,
                             num_workers=cfg.num_workers, class_names=prepared.class_names)
        res = fit_and_test(dm, lambda: fusion_gcn(prepared.num_classes, variant, **kwargs), cfg,
                           num_classes=prepared.num_classes)
        scores[name].append(percent(res.metrics["accuracy"]))
        seconds[name].append(res.fit_seconds / max(res.epochs_trained, 1))
        epochs = res.epochs_trained
    held = [sorted({int(g) for g in prepared.groups[v]}) if prepared.groups is not None else [] for _, v in splits]
    rows = []
    for name, prep in settings.items():
        mean, std = mean_std(scores[name])
        rows.append([name, prep.imu_pad, prep.imu_scale, round(mean, 2), round(std, 2),
                     " / ".join(f"{a:.1f}" for a in scores[name]), " / ".join(" ".join(map(str, h)) for h in held),
                     " / ".join(str(len(f)) for f, _ in splits), " / ".join(str(len(v)) for _, v in splits),
                     epochs, prep.frames, round(float(np.mean(seconds[name])), 1)])
    return rows


def probe_winner(rows: Sequence[Sequence]) -> tuple[str, str]:
    """(IMU pad, IMU scale) of the probe line with the highest mean validation accuracy."""
    best = max(rows, key=lambda r: float(r[PROBE_HEADER.index("val accuracy")]))
    return str(best[1]), str(best[2])
