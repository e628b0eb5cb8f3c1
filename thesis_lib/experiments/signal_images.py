"""Chapter 3: signal images of a dataset, classified by EfficientNet, over seeds (Tables 3.3-3.11).

One *row* of Tables 3.3-3.11 is (representation, modality, AIS on/off) on one protocol. This
module opens nothing itself: the notebook opens a dataset through :mod:`thesis_lib.data.registry`
(real where present, a marked stand-in only where the parameters allow), :func:`prepare` applies
the table's protocol and the profile's per-class cap, and :func:`run_table` renders the images
(sparse §3.3.3 or dense §3.3.4, fused by §3.3.2 where asked), runs ``fit_and_test`` for each seed
and aggregates mean and standard deviation. :func:`cells` turns the results into thesis cells
(kind ``result``, in %), :func:`summary_3_11` assembles Table 3.11 from the other tables.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

from ..data.record import Record
from ..data.sample import Sample
from ..training.classification import Augment, RunResult, SignalImageDataModule, TrainConfig, fit_and_test, mean_std
from ..models.cnn import input_normalization
from .base import Cell, RowSpec, percent

REPRESENTATIONS = ("sparse", "dense")


@dataclass(frozen=True)
class SignalImageRow(RowSpec):
    """One "ours" row of a Chapter-3 table: representation x modality (or persons) x AIS."""

    representation: str = "dense"  # "sparse" | "dense"
    modality: str = "skeleton"  # "skeleton" | "inertial" | "fused" | "csi" | "mocap"
    ais: bool = False
    persons: int | None = None  # UAV-Human: 1 or 2 persons in the image


def _title(rep: str, mod: str, ais: bool) -> str:
    return f"Ours ({rep.title()}, {mod.title()}{', AIS' if ais else ''})"


#: Table 3.4: sparse/dense x skeleton/inertial/fused x AIS off/on, in the thesis' order.
UTD_MHAD_ROWS = tuple(SignalImageRow("3.4", _title(rep, mod, ais), rep, mod, ais)
                      for rep in REPRESENTATIONS for mod in ("skeleton", "inertial", "fused") for ais in (False, True))


def _rows(table: str, names_reps: Sequence[tuple[str, str, bool]], **kw) -> tuple[SignalImageRow, ...]:
    return tuple(SignalImageRow(table, name, rep, ais=ais, **kw) for name, rep, ais in names_reps)


#: The "ours" rows of the other Chapter-3 tables (names as in params/thesis_tables.yaml).
TABLE_ROWS: dict[str, tuple[SignalImageRow, ...]] = {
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


#: table part -> (registry dataset, protocol, the thesis column it fills or None for the table's own)
TABLE_PARTS: dict[str, tuple[str, str, str | None]] = {
    "3.3/CS": ("ntu120", "cross_subject", "CS"), "3.3/CV": ("ntu120", "cross_setup", "CV"),
    "3.4": ("utd_mhad", "cross_subject", None), "3.5": ("aril", "authors_split", None),
    "3.6": ("simitate", "80_20", None), "3.7": ("etri_activity3d", "cross_subject", None),
    "3.8": ("toyota_smarthome", "cross_subject", None), "3.9": ("uav_human", "csv1", None),
    "3.10": ("kinetics400", "train_val", None),
}


#: Figs. 3.8-3.15 analogues: table part -> (row whose confusion matrix is shown, figure name).
#: Fig. 3.9 shows three UTD-MHAD rows (dense, no AIS: inertial, skeleton, fused).
CONFUSION_FIGURES: dict[str, tuple[tuple[str, str], ...]] = {
    "3.3/CS": (("Ours (Dense)", "fig3_8_ntu120_cs"),), "3.3/CV": (("Ours (Dense)", "fig3_8_ntu120_cv"),),
    "3.4": tuple((f"Ours (Dense, {m})", f"fig3_9_utd_mhad_dense_{m.lower()}") for m in ("Inertial", "Skeleton", "Fused")),
    "3.5": (("Ours (Dense)", "fig3_10_aril"),), "3.6": (("Ours (Sparse, Raw)", "fig3_11_simitate"),),
    "3.7": (("Ours (dense)", "fig3_12_etri"),), "3.8": (("Ours (Dense)", "fig3_13_toyota_smarthome"),),
    "3.9": (("Ours (Dense, AIS)", "fig3_14_uav_human"),), "3.10": (("Ours (Dense)", "fig3_15_kinetics400"),),
}


def confusion_figures(part: str, results: dict[str, "RowResult"], prepared: "Prepared"):
    """``(name, caption, figure)`` of the part's confusion matrices, summed over seeds."""
    out = []
    for row, name in CONFUSION_FIGURES.get(part, ()):
        if row in results:
            runs = results[row].runs
            cm = np.sum([r.confusion for r in runs], axis=0)
            title = f"{prepared.dataset} {row} ({prepared.source}, {len(runs)} seeds)"
            out.append((name, f"Confusion matrix, {prepared.dataset}, {row}", confusion_figure(cm, prepared.class_names, title)))
    return out


def select_rows(table: str, rows: Sequence[str] | None) -> list[SignalImageRow]:
    """The rows of ``table`` named in ``rows`` (all for ``None``), in the table's order; an unknown
    name is an error that lists the table's rows (a typo would otherwise drop a row silently)."""
    specs = list(TABLE_ROWS[table])
    if rows is None:
        return specs
    unknown = [r for r in rows if r not in {s.row for s in specs}]
    if unknown:
        raise ValueError(f"Table {table} has no row(s) {unknown}; its rows are {[s.row for s in specs]}")
    return [s for s in specs if s.row in set(rows)]


def parts_of(table: str) -> list[str]:
    """The parts of a table: "3.3" has a cross-subject and a cross-setup part, the others one."""
    return [k for k in TABLE_PARTS if k.split("/")[0] == table]


def cap_per_class(idx: np.ndarray, labels: np.ndarray, per_class: int | None) -> np.ndarray:
    """The first ``per_class`` indices of every class (all of them for ``None``), sorted."""
    idx = np.asarray(idx, dtype=np.int64)
    if per_class is None:
        return idx
    keep = [idx[labels[idx] == c][:per_class] for c in np.unique(labels[idx])]
    return np.sort(np.concatenate(keep)) if keep else idx


@dataclass
class Prepared:
    """The records one table part trains and tests on, after its protocol and the per-class cap.

    ``records`` holds the capped training records first, then the test records;
    ``train``/``test`` index into it.
    """

    dataset: str
    records: list
    labels: np.ndarray
    train: np.ndarray
    test: np.ndarray
    groups: np.ndarray | None
    class_names: tuple[str, ...]
    source: str
    protocol: str
    note: str = ""

    @property
    def num_classes(self) -> int:
        return len(self.class_names)

    def sizes(self) -> dict:
        return {"train": int(len(self.train)), "test": int(len(self.test)), "classes": self.num_classes}


def prepare(dataset, protocol: str, *, per_class: int | None = None) -> Prepared:
    """Apply ``protocol`` of an opened :class:`~thesis_lib.data.registry.Dataset` and the cap.

    Only the capped records are read or generated (a synthetic stand-in is lazy).
    """
    split = dataset.split(protocol)
    labels = np.asarray(dataset.labels, dtype=np.int64)
    train, test = cap_per_class(split.train, labels, per_class), cap_per_class(split.test, labels, per_class)
    used = np.concatenate([train, test])
    groups = dataset.groups
    note = "; ".join(x for x in (dataset.note, split.info.get("note", "")) if x)
    return Prepared(dataset.name, [dataset.records[int(i)] for i in used], labels[used], np.arange(len(train)),
                    np.arange(len(train), len(used)), None if groups is None else np.asarray(groups)[used],
                    tuple(dataset.class_names), dataset.source, split.name, note)


def row_samples(records: Sequence[Record], spec: SignalImageRow,
                fused_scaling: str = "whole_image") -> tuple[list[Sample], bool]:
    """The samples one row draws from records, and whether signal reduction was already applied.

    ``fused`` is S_fused = (S_skeleton | S_inertial): fusion resamples the 50 Hz IMU to the
    skeleton's frame count (§3.3.2). For the sparse image the signal reduction is applied to each
    part before fusion (§3.3.1: "we suggest applying signal reduction before fusion"), so the
    sparse renderer must then not reduce again (see ``image_params``). ``persons=1`` keeps the
    first person only (UAV-Human's "1 person" rows). ``fused_scaling`` is the value scaling of
    the fused parts (:mod:`thesis_lib.representations.scaling`): the thesis's ``whole_image``, or
    ``per_modality`` (each modality to [0, 1] before fusion; both renderers then scale the whole
    image as before).
    """
    from ..representations.fusion import fuse_samples
    from ..representations.scaling import scale_parts

    if spec.modality == "fused":
        prereduced = spec.representation == "sparse"
        return [fuse_samples(scale_parts([r["skeleton"], r["inertial"]], fused_scaling), length="first",
                             reduce=prereduced) for r in records], prereduced
    samples = [r[spec.modality] for r in records]
    if spec.persons == 1:
        samples = [s.with_data(s.data[:1]) if s.axes[0] == "person" else s for s in samples]
    return samples, False


def _cache_id(prepared: Prepared, spec: SignalImageRow, fused_scaling: str = "whole_image") -> str:
    tag = spec.modality + ("/person1" if spec.persons == 1 else "")
    if spec.modality == "fused" and fused_scaling != "whole_image":  # other samples, so another key
        tag += f"/{fused_scaling}"
    return f"{prepared.dataset}/{prepared.source}/{tag}/n={len(prepared.records)}"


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
                                   class_names=class_names, mean_std=input_normalization(config.arch))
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


def run_table(prepared: Prepared, specs: Sequence[SignalImageRow], config: TrainConfig, *, seeds: Sequence[int],
              image_size: dict | int, log_dir: str | Path, cache_root: str | Path | None = None,
              val_fraction: float = 0.25, ais: bool = True, desc: str | None = None,
              row_seeds: dict[str, Sequence[int]] | None = None,
              fused_scaling: str = "whole_image") -> dict[str, RowResult]:
    """Every row of one table part: images (cached), then ``run_row`` over the seeds
    (``row_seeds[row]`` where given, e.g. fewer seeds for the rows outside a CPU budget's headline);
    fused rows scale their parts by ``fused_scaling`` (see :func:`row_samples`).

    With ``config.selection == "val"`` a validation split is carved from the training part per
    seed: whole subjects where the records have subject ids (``fraction`` of the training
    subjects), else a stratified fraction of training samples; the test part is never used for
    selection. Rows with AIS are skipped when ``ais`` is False. Progress goes to the terminal of
    whoever runs the notebook (:mod:`thesis_lib.progress`), not into the notebook.
    """
    from ..data.splits import holdout
    from ..progress import steps, terminal

    results: dict[str, RowResult] = {}
    todo = [spec for spec in specs if ais or not spec.ais]
    for spec in steps(todo, desc or f"Table {todo[0].table if todo else ''}", label=lambda sp: sp.row):
        size = image_size[spec.representation] if isinstance(image_size, dict) else int(image_size)
        samples, prereduced = row_samples(prepared.records, spec, fused_scaling)
        images = build_images(samples, spec.representation, size, _cache_id(prepared, spec, fused_scaling),
                              cache_root=cache_root, prereduced=prereduced)
        carve = None
        if config.selection == "val":
            groups = prepared.groups
            by = "group" if groups is not None and len(np.unique(groups[prepared.train])) > 1 else "stratified"

            def carve(seed, by=by):
                return holdout(prepared.train, prepared.labels, fraction=val_fraction, seed=seed, by=by, groups=groups)
        res = run_row(spec.row, images, prepared.labels, prepared.train, [], prepared.test, config,
                      seeds=(row_seeds or {}).get(spec.row, seeds),
                      log_dir=Path(log_dir) / f"table{spec.table}", image_size=size,
                      augment=ais_for(spec.representation, spec.ais), num_classes=prepared.num_classes,
                      class_names=prepared.class_names, carve=carve)
        results[spec.row] = res
        m, sd = res.metrics_mean, res.metrics_std
        terminal(f"  Table {spec.table} {spec.row}: accuracy {percent(m['accuracy']):.1f} ± "
                 f"{percent(sd['accuracy']):.1f} ({len(res.runs)} seeds, {res.seconds:.0f} s, {prepared.source})")
    return results


@dataclass(frozen=True)
class Recipe:
    """A candidate training recipe of the CPU profiles: TrainConfig fields plus the image size."""

    name: str
    image_size: int
    epochs: int
    fields: dict = field(default_factory=dict)  # TrainConfig fields (arch, weights_path, optimizer, lr, ...)

    def config(self, base: TrainConfig) -> TrainConfig:
        return dataclasses.replace(base.scaled(int(self.epochs)), **self.fields)

    @classmethod
    def from_params(cls, entry: dict) -> "Recipe":
        entry = dict(entry)
        return cls(str(entry.pop("name")), int(entry.pop("image_size")), int(entry.pop("epochs")), entry)


@dataclass
class SearchResult:
    recipe: Recipe
    val_accuracy: float  # %
    seconds: float
    init: str
    config: TrainConfig


def recipe_search(prepared: Prepared, spec: SignalImageRow, recipes: Sequence[Recipe], base: TrainConfig, *,
                  log_dir: str | Path, cache_root: str | Path | None = None, val_fraction: float = 0.25,
                  seed: int = 0) -> list[SearchResult]:
    """Each recipe trained on part of the *training* subjects and scored on the held-out ones.

    The validation subjects are carved from the training part (``holdout`` by subject, else
    stratified); the protocol's test part is not touched, so the best recipe can be chosen by
    its validation accuracy and then run on the test split once.
    """
    from ..data.splits import holdout
    from ..progress import steps

    groups = prepared.groups
    by = "group" if groups is not None and len(np.unique(groups[prepared.train])) > 1 else "stratified"
    fit_idx, val_idx = holdout(prepared.train, prepared.labels, fraction=val_fraction, seed=seed, by=by, groups=groups)
    samples, prereduced = row_samples(prepared.records, spec)
    out = []
    for recipe in steps(recipes, f"Recipe search ({spec.row})", label=lambda r: r.name):
        images = build_images(samples, spec.representation, recipe.image_size, _cache_id(prepared, spec),
                              cache_root=cache_root, prereduced=prereduced)
        cfg = dataclasses.replace(recipe.config(base), selection="last", seed=int(seed))
        # The held-out training subjects play the test part here: fit_and_test scores them once.
        res = run_row(f"search {recipe.name}", images, prepared.labels, fit_idx, [], val_idx, cfg, seeds=[seed],
                      log_dir=Path(log_dir) / "recipe_search", image_size=recipe.image_size,
                      num_classes=prepared.num_classes, class_names=prepared.class_names)
        out.append(SearchResult(recipe, percent(res.metrics_mean["accuracy"]), res.seconds, res.runs[0].init, cfg))
    return out


SEARCH_HEADER = ("recipe", "init", "arch", "image", "epochs", "optimizer", "lr", "schedule", "validation accuracy",
                 "seconds")


def search_rows(results: Sequence[SearchResult]) -> list[list]:
    return [[r.recipe.name, r.init, r.config.arch, f"{r.recipe.image_size}px", r.config.max_epochs,
             r.config.optimizer, r.config.lr, r.config.schedule, round(r.val_accuracy, 1), round(r.seconds, 1)]
            for r in results]


def cells(results: dict[str, RowResult], table: str, columns: dict[str, str], source: str) -> list[Cell]:
    """Thesis cells of one table part: ``columns`` maps a thesis column to a metric key; in %."""
    return [Cell(table, row, column, percent(res.metrics_mean[metric]), kind="result", unit="%", source=source,
                 std=percent(res.metrics_std[metric]), seeds=len(res.runs))
            for row, res in results.items() for column, metric in columns.items()]


def part_columns(part: str) -> dict[str, str]:
    """The thesis columns a table part fills: "3.3/CS" fills column "CS" with accuracy."""
    column = TABLE_PARTS[part][2]
    return {column: "accuracy"} if column else TABLE_COLUMNS[part.split("/")[0]]


def headline_rows(table: str) -> list[str]:
    """The rows of ``table`` that Table 3.11 repeats (the headline rows of a CPU budget)."""
    return list(dict.fromkeys(src_row for part, src_row in SUMMARY_3_11.values() if part.split("/")[0] == table))


def summary_3_11(results: dict[str, dict[str, RowResult]], sources: dict[str, str]) -> list[Cell]:
    """Table 3.11 from the results of Tables 3.3-3.6 (``results[part][row]``), per SUMMARY_3_11."""
    out = []
    for (row, column), (part, src_row) in SUMMARY_3_11.items():
        res = results.get(part, {}).get(src_row)
        if res is not None:
            out.append(Cell("3.11", row, column, percent(res.metrics_mean["accuracy"]), kind="result", unit="%",
                            source=sources[part], std=percent(res.metrics_std["accuracy"]), seeds=len(res.runs),
                            note=f"repeats Table {part.split('/')[0]}, {src_row}"))
    return out


def vs_thesis(results: dict[str, RowResult], thesis_table, column: str = "Accuracy") -> list[list]:
    """Rows ``[row, thesis, regenerated, std, delta, seeds, selection]`` for a side-by-side table (%)."""
    rows = []
    for row, r in results.items():
        ours = round(percent(r.metrics_mean["accuracy"]), 1)
        printed = thesis_table.cell(row, column)
        rows.append([row, printed, ours, round(percent(r.metrics_std["accuracy"]), 1),
                     None if printed is None else round(ours - printed, 1), len(r.runs), r.selection])
    return rows


DETAIL_HEADER = ("row", "accuracy", "std", "mpcA", "top5", "f1_macro", "seeds", "selection", "epochs", "image",
                 "init", "precision", "seconds")


def detail_rows(results: dict[str, RowResult], image_size) -> list[list]:
    """Per-row details for the run table (percent; selection rule and training length included)."""
    rows = []
    for row, res in results.items():
        m, s = res.metrics_mean, res.metrics_std
        rep = "sparse" if "Sparse" in row or "sparse" in row else "dense"
        size = image_size[rep] if isinstance(image_size, dict) else image_size
        rows.append([row, round(percent(m["accuracy"]), 2), round(percent(s["accuracy"]), 2), round(percent(m["mpcA"]), 2),
                     round(percent(m.get("top5", float("nan"))), 2), round(percent(m["f1_macro"]), 2), len(res.runs),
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


__all__ = ["REPRESENTATIONS", "SignalImageRow", "UTD_MHAD_ROWS", "TABLE_ROWS", "TABLE_COLUMNS", "TABLE_PARTS",
           "SUMMARY_3_11", "CONFUSION_FIGURES", "confusion_figures", "select_rows", "parts_of", "cap_per_class", "Prepared", "prepare", "row_samples", "image_params", "ais_for",
           "build_images", "RowResult", "run_row", "train_config", "run_table", "cells", "part_columns", "summary_3_11",
           "vs_thesis", "headline_rows", "Recipe", "SearchResult", "recipe_search", "SEARCH_HEADER", "search_rows", "detail_rows", "DETAIL_HEADER", "confusion_figure"]
