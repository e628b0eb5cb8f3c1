"""The Chapter-3 experiment: signal images of a dataset, trained and tested over seeds.

One *row* of Tables 3.3-3.11 is (representation, modality, AIS on/off) on one protocol; this
module turns samples into images (sparse §3.3.3 or dense §3.3.4 representation, fused by
§3.3.2 where asked), runs ``fit_and_test`` for each seed and aggregates mean and standard
deviation. Notebook 02 only chooses rows and writes the results.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

from ..data.sample import Sample
from .classification import Augment, RunResult, SignalImageDataModule, TrainConfig, fit_and_test, mean_std

REPRESENTATIONS = ("sparse", "dense")


@dataclass(frozen=True)
class RowSpec:
    """One "ours" row of a Chapter-3 table: representation x modality (or persons) x AIS."""

    table: str
    row: str  # exactly as in params/thesis_tables.yaml
    representation: str  # "sparse" | "dense"
    modality: str = "skeleton"  # "skeleton" | "inertial" | "fused" | "csi" | "mocap"
    ais: bool = False
    persons: int | None = None  # UAV-Human: 1 or 2 persons in the image


def _title(rep: str, mod: str, ais: bool) -> str:
    return f"Ours ({rep.title()}, {mod.title()}{', AIS' if ais else ''})"


#: Table 3.4: sparse/dense x skeleton/inertial/fused x AIS off/on, in the thesis' order.
UTD_MHAD_ROWS = tuple(RowSpec("3.4", _title(rep, mod, ais), rep, mod, ais)
                      for rep in REPRESENTATIONS for mod in ("skeleton", "inertial", "fused") for ais in (False, True))


def _rows(table: str, names_reps: Sequence[tuple[str, str, bool]], **kw) -> tuple[RowSpec, ...]:
    return tuple(RowSpec(table, name, rep, ais=ais, **kw) for name, rep, ais in names_reps)


#: The "ours" rows of the other Chapter-3 tables (names as in params/thesis_tables.yaml).
TABLE_ROWS: dict[str, tuple[RowSpec, ...]] = {
    "3.3": _rows("3.3", [("Ours (Sparse, AIS)", "sparse", True), ("Ours (Dense)", "dense", False)]),
    "3.4": UTD_MHAD_ROWS,
    "3.5": _rows("3.5", [("Ours (Sparse)", "sparse", False), ("Ours (Sparse, AIS)", "sparse", True),
                         ("Ours (Dense)", "dense", False), ("Ours (Dense, AIS)", "dense", True)], modality="csi"),
    "3.6": _rows("3.6", [("Ours (Sparse, Raw)", "sparse", False), ("Ours (Sparse, AIS)", "sparse", True),
                         ("Ours (Dense, Raw)", "dense", False), ("Ours (Dense, AIS)", "dense", True)], modality="mocap"),
    "3.7": _rows("3.7", [("Ours (dense)", "dense", False), ("Ours (dense, AIS)", "dense", True)]),
    "3.8": _rows("3.8", [("Ours (Dense)", "dense", False)]),
    "3.9": _rows("3.9", [("Ours (Dense)", "dense", False), ("Ours (Dense, AIS)", "dense", True)], persons=1)
    + _rows("3.9", [("Ours (Dense, 2 persons)", "dense", False), ("Ours (Dense, 2 persons, AIS)", "dense", True)],
            persons=2),
    "3.10": _rows("3.10", [("Ours (Dense)", "dense", False), ("Ours (Dense, AIS)", "dense", True)]),
}

#: table -> {thesis column: metric key}
TABLE_COLUMNS: dict[str, dict[str, str]] = {
    "3.4": {"Accuracy": "accuracy"}, "3.5": {"Accuracy": "accuracy"},
    "3.6": {"Accuracy": "accuracy", "mpcA": "mpcA"}, "3.7": {"Accuracy": "accuracy"},
    "3.8": {"CS mpcA": "mpcA"}, "3.9": {"Accuracy (CSv1)": "accuracy"},
    "3.10": {"Top 1": "accuracy", "Top 5": "top5"},
}

#: Table 3.11 summary: (row, column) <- (table, row, metric). "Ours (Sparse)" repeats the AIS
#: results of Tables 3.3-3.6 (as the thesis does); "Ours (Dense)" the un-augmented dense ones.
SUMMARY_3_11 = {
    ("Ours (Sparse)", "NTU 120 CS"): ("3.3/CS", "Ours (Sparse, AIS)"),
    ("Ours (Sparse)", "NTU 120 CV"): ("3.3/CV", "Ours (Sparse, AIS)"),
    ("Ours (Sparse)", "UTD-MHAD Skl"): ("3.4", "Ours (Sparse, Skeleton, AIS)"),
    ("Ours (Sparse)", "UTD-MHAD IMU"): ("3.4", "Ours (Sparse, Inertial, AIS)"),
    ("Ours (Sparse)", "UTD-MHAD Fused"): ("3.4", "Ours (Sparse, Fused, AIS)"),
    ("Ours (Sparse)", "Simitate MoCap"): ("3.6", "Ours (Sparse, AIS)"),
    ("Ours (Sparse)", "ARIL Wi-Fi"): ("3.5", "Ours (Sparse, AIS)"),
    ("Ours (Dense)", "NTU 120 CS"): ("3.3/CS", "Ours (Dense)"),
    ("Ours (Dense)", "NTU 120 CV"): ("3.3/CV", "Ours (Dense)"),
    ("Ours (Dense)", "UTD-MHAD Skl"): ("3.4", "Ours (Dense, Skeleton)"),
    ("Ours (Dense)", "UTD-MHAD IMU"): ("3.4", "Ours (Dense, Inertial)"),
    ("Ours (Dense)", "UTD-MHAD Fused"): ("3.4", "Ours (Dense, Fused)"),
    ("Ours (Dense)", "Simitate MoCap"): ("3.6", "Ours (Dense, Raw)"),
    ("Ours (Dense)", "ARIL Wi-Fi"): ("3.5", "Ours (Dense)"),
}


def utd_mhad_samples(pairs: Sequence[tuple[Sample, Sample]], modality: str, representation: str) -> list[Sample]:
    """The UTD-MHAD samples one row draws: skeleton, inertial, or S_fused = (S_skeleton | S_inertial).

    Fusion resamples the 50 Hz IMU to the skeleton's frame count (§3.3.2). For the sparse image
    the signal reduction is applied to each part before fusion (§3.3.1: "we suggest applying signal
    reduction before fusion"), so the sparse renderer must then not reduce again
    (see ``image_params``).
    """
    from ..representations.fusion import fuse_samples

    if modality == "skeleton":
        return [p[0] for p in pairs]
    if modality == "inertial":
        return [p[1] for p in pairs]
    if modality == "fused":
        return [fuse_samples(list(p[:2]), length="first", reduce=representation == "sparse") for p in pairs]
    raise ValueError(f"unknown UTD-MHAD modality {modality!r}")


def image_params(representation: str, size: int, prereduced: bool = False) -> dict:
    """Renderer parameters: sparse drawn at size x size (reduction on unless already done per part);
    dense one row per point and ``size`` columns (rows are stretched by the DataModule)."""
    if representation == "sparse":
        return {"height": size, "width": size, "reduce": not prereduced}
    if representation == "dense":
        return {"width": size}
    raise ValueError(f"unknown representation {representation!r}; expected one of {REPRESENTATIONS}")


def ais_for(representation: str, enabled: bool, **params):
    """The AIS augmentation for a representation (fill = its background: white sparse, black dense)."""
    if not enabled:
        return None
    from ..representations.augment import AIS

    return AIS(fill=255 if representation == "sparse" else 0, **params)


def build_images(samples: Sequence[Sample], representation: str, size: int, dataset_id: str, *,
                 cache_root: str | Path | None = None, prereduced: bool = False, workers: int = 2):
    """Render ``samples`` once through the shared representation cache (or in memory without one).

    Returns an indexable of H x W x 3 uint8 images (a ``CacheEntry`` or an array).
    """
    from ..representations import render

    params = image_params(representation, size, prereduced)
    if cache_root is None:
        return np.stack([render(representation, s, **params) for s in samples])
    from ..representations.cache import RepresentationCache

    return RepresentationCache(cache_root).build(samples, representation, params, dataset_id,
                                                 workers=workers, progress=False)


@dataclass
class RowResult:
    """Mean and std over seeds of one table row, with every run's result."""

    row: str
    metrics_mean: dict[str, float]
    metrics_std: dict[str, float]
    runs: list[RunResult] = field(default_factory=list)
    seconds: float = 0.0

    @property
    def selection(self) -> str:
        return "; ".join(sorted({r.selection.split(" (")[0] for r in self.runs}))

    def mean_confusion(self) -> np.ndarray:
        return np.mean([r.confusion for r in self.runs], axis=0)


def run_row(row: str, images, labels, train_idx, val_idx, test_idx, config: TrainConfig, *, seeds: Sequence[int],
            log_dir: str | Path, image_size: int | None = None, augment: Augment | None = None,
            num_classes: int | None = None, class_names: Sequence[str] | None = None,
            carve: Callable[[int], tuple[np.ndarray, np.ndarray]] | None = None) -> RowResult:
    """Train/test one row once per seed; ``carve(seed) -> (fit_idx, val_idx)`` re-draws the
    validation split per seed where given (else ``train_idx``/``val_idx`` are used as they are)."""
    t0 = time.perf_counter()
    runs = []
    slug = "".join(c if c.isalnum() else "_" for c in row).strip("_")
    for seed in seeds:
        fit_idx, v_idx = carve(seed) if carve is not None else (train_idx, val_idx)
        dm = SignalImageDataModule(images, labels, fit_idx, v_idx, test_idx, batch_size=config.batch_size,
                                   num_workers=config.num_workers, image_size=image_size, augment=augment,
                                   class_names=class_names)
        cfg = dataclasses.replace(config, seed=int(seed))
        runs.append(fit_and_test(dm, cfg, log_dir=log_dir, run_name=f"{slug}/seed{seed}", num_classes=num_classes))
    keys = runs[0].metrics.keys()
    stats = {k: mean_std([r.metrics[k] for r in runs]) for k in keys}
    return RowResult(row, {k: v[0] for k, v in stats.items()}, {k: v[1] for k, v in stats.items()}, runs,
                     time.perf_counter() - t0)



# -- a whole table ---------------------------------------------------------------------------

def train_config(*, epochs: int | None, selection: str, optimizer: str = "sgd", lr: float = 0.1,
                 lr_step_epochs: int | None = None, **fields) -> TrainConfig:
    """The run configuration of a profile.

    ``epochs=None`` is the thesis protocol (SGD 0.1, StepLR x0.1 / 30 epochs, at least 150 epochs,
    early stopping and checkpoint on validation accuracy); an int compresses the schedule to that
    many epochs (``TrainConfig.scaled``), with ``lr_step_epochs`` overriding the scaled period.
    """
    base = TrainConfig(optimizer=optimizer, lr=lr, selection=selection, **fields)
    if epochs is None:
        return base
    cfg = base.scaled(int(epochs), selection=selection)
    return cfg if lr_step_epochs is None else dataclasses.replace(cfg, lr_step_epochs=int(lr_step_epochs))


def _samples_for(bundle, spec: RowSpec) -> tuple[list, str, bool]:
    """(samples to render, dataset id for the cache, signal reduction already applied)."""
    from .protocols import first_person

    if bundle.dataset == "utd_mhad":
        return (utd_mhad_samples(bundle.samples, spec.modality, spec.representation),
                f"{bundle.dataset}/{bundle.source}/{spec.modality}/n={len(bundle.samples)}",
                spec.modality == "fused" and spec.representation == "sparse")
    samples = bundle.samples
    tag = "all"
    if spec.persons == 1:
        samples, tag = [first_person(s) for s in samples], "person1"
    return samples, f"{bundle.dataset}/{bundle.source}/{tag}/n={len(samples)}", False


def run_table(bundle, specs: Sequence[RowSpec], config: TrainConfig, *, seeds: Sequence[int],
              image_size: dict | int, log_dir: str | Path, cache_root: str | Path | None = None,
              val_fraction: float = 0.25, ais: bool = True, progress: Callable[[str], None] | None = print
              ) -> dict[str, RowResult]:
    """Every row of one table on one bundle: images (cached), then ``run_row`` over the seeds.

    With ``config.selection == "val"`` a validation split is carved from the training part per
    seed: whole subjects where the bundle has subject ids (``thesis_lib.data.splits``-style,
    ``fraction`` of the training subjects), else a stratified fraction of training samples.
    Rows with AIS are skipped when ``ais`` is False.
    """
    from ..data.splits import holdout

    results: dict[str, RowResult] = {}
    for spec in specs:
        if spec.ais and not ais:
            continue
        size = image_size[spec.representation] if isinstance(image_size, dict) else int(image_size)
        samples, dataset_id, prereduced = _samples_for(bundle, spec)
        images = build_images(samples, spec.representation, size, dataset_id, cache_root=cache_root,
                              prereduced=prereduced)
        carve = None
        if config.selection == "val":
            by = "group" if bundle.groups is not None and len(np.unique(bundle.groups[bundle.train])) > 1 else "stratified"

            def carve(seed, by=by):
                return holdout(bundle.train, bundle.labels, fraction=val_fraction, seed=seed, by=by,
                                        groups=bundle.groups)
        res = run_row(spec.row, images, bundle.labels, bundle.train, [], bundle.test, config, seeds=seeds,
                      log_dir=Path(log_dir) / f"table{spec.table}", image_size=size,
                      augment=ais_for(spec.representation, spec.ais), num_classes=bundle.num_classes,
                      class_names=bundle.class_names, carve=carve)
        results[spec.row] = res
        if progress is not None:
            m, s = res.metrics_mean, res.metrics_std
            progress(f"Table {spec.table} {spec.row}: accuracy {100 * m['accuracy']:.1f} ± {100 * s['accuracy']:.1f} "
                     f"(mpcA {100 * m['mpcA']:.1f}, {len(res.runs)} seeds, {res.seconds:.0f} s, {bundle.source})")
    return results


def cells(results: dict[str, RowResult], columns: dict[str, str]) -> list[dict]:
    """Long-format thesis cells: ``columns`` maps a table column to a metric key; values in percent."""
    out = []
    for row, res in results.items():
        for column, metric in columns.items():
            out.append({"row": row, "column": column, "value": 100 * res.metrics_mean[metric],
                        "std": 100 * res.metrics_std[metric], "seeds": len(res.runs)})
    return out


DETAIL_HEADER = ("row", "accuracy", "std", "mpcA", "top5", "f1_macro", "seeds", "selection", "epochs", "image",
                 "init", "precision", "seconds")


def detail_rows(results: dict[str, RowResult], image_size) -> list[list]:
    """Per-row details for the run table (percent; selection rule and training length included)."""
    rows = []
    for row, res in results.items():
        m, s = res.metrics_mean, res.metrics_std
        rep = "sparse" if "Sparse" in row or "sparse" in row else "dense"
        size = image_size[rep] if isinstance(image_size, dict) else image_size
        rows.append([row, round(100 * m["accuracy"], 2), round(100 * s["accuracy"], 2), round(100 * m["mpcA"], 2),
                     round(100 * m.get("top5", float("nan")), 2), round(100 * m["f1_macro"], 2), len(res.runs),
                     res.selection, res.runs[0].epochs_trained, f"{size}x{size}", res.runs[0].init,
                     res.runs[0].precision, round(res.seconds, 1)])
    return rows


def confusion_figure(confusion: np.ndarray, class_names: Sequence[str], title: str):
    """A row-normalised confusion matrix (true class rows, predicted columns) with class names."""
    import matplotlib.pyplot as plt

    cm = np.asarray(confusion, dtype=np.float64)
    rows = cm.sum(axis=1, keepdims=True)
    norm = np.divide(cm, rows, out=np.zeros_like(cm), where=rows > 0)
    k = len(cm)
    side = min(14.0, 3.0 + 0.28 * k)
    fig, ax = plt.subplots(figsize=(side, side * 0.9))
    im = ax.imshow(norm, cmap="viridis", vmin=0, vmax=1)
    if k <= 60:
        ax.set_xticks(range(k), [str(c)[:18] for c in class_names], rotation=90, fontsize=max(4, 9 - k // 10))
        ax.set_yticks(range(k), [str(c)[:18] for c in class_names], fontsize=max(4, 9 - k // 10))
    ax.set_xlabel("predicted")
    ax.set_ylabel("true")
    ax.set_title(title, fontsize=9)
    fig.colorbar(im, ax=ax, fraction=0.046, pad=0.04)
    fig.tight_layout()
    return fig


__all__ = ["REPRESENTATIONS", "RowSpec", "UTD_MHAD_ROWS", "utd_mhad_samples", "image_params", "ais_for", "build_images",
           "RowResult", "run_row", "TABLE_ROWS", "TABLE_COLUMNS", "SUMMARY_3_11", "train_config", "run_table", "cells", "detail_rows", "DETAIL_HEADER",
           "confusion_figure"]
