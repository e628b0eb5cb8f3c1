"""Chapter 5: one-shot recognition by deep metric learning, SL-DML and Skeleton-DML (Tables 5.1-5.10).

One :class:`OneShotSpec` is one cell of a Chapter-5 table: the table's row *and* column, because
the columns differ in what is trained (Table 5.3: skeleton / inertial / fused; Table 5.8: SL-DML /
Skeleton-DML; Table 5.9: embedding sizes). :func:`run` turns a spec on an opened dataset into a
:class:`SpecResult`: the images of the spec's modality and representation, the one-shot split of
its protocol, :func:`~thesis_lib.training.metric_learning.fit_and_evaluate` once per seed, and the
one-shot accuracy in % (mean and std over seeds). :func:`cells` writes them as thesis cells (kind
``result``, unit ``%``).

Methods (thesis §5.3, §5.4, §5.5.1):

* ``sl_dml``: the dense signal image (§5.3.2 = the dense representation of Chapter 3), triplet
  margin loss (margin 0.1) with the multi-similarity miner (epsilon 0.05), alpha = beta = 0.5;
* ``skeleton_dml``: the Skeleton-DML image (§5.4.2), multi-similarity loss and miner, unweighted.
  Table 5.10 trains every related representation with this recipe ("The overall training
  procedure was identical ... only differed in the underlying representation"); its SL-DML row is
  the SL-DML run (the 50.9 % of Tables 5.1/5.7).

Protocols and the rules the thesis leaves open:

* UTD-MHAD (Tables 5.3-5.5, real data): :mod:`thesis_lib.data.one_shot` (first K actions
  auxiliary; reference ``s1_t1``; IMU on wrist a1-a21, thigh a22-a27). Table 5.5's inter-modal
  runs train on one modality's images and evaluate on the other's. :func:`class_draws` re-runs a
  cell with its classes drawn at random (:func:`draw_split`: Table 5.3's auxiliary actions, Table
  5.4's 6 of the 21 wrist actions), reported beside the fixed rule: the thesis gives no class list,
  so the spread over draws says how much the choice matters.
* NTU RGB+D 120 (Tables 5.1, 5.2, 5.7-5.10): the official 100/20 one-shot protocol
  (:func:`thesis_lib.data.splits.ntu120_one_shot`; auxiliary reduction = the first K auxiliary
  actions). Its sizes are exact from the sample statistics (:func:`ntu_protocol_rows`). Without the
  skeleton files the runs use the registry's synthetic stand-in (marked ``synthetic``: a pipeline
  check, never a reproduction); its references follow the official exemplar rule where the
  stand-in has such a sample, else the first sample of the class (:func:`ntu_split`).
* Simitate (Table 5.6): evaluation classes zickzack, mix, close, bring (§5.5.2), auxiliary the
  first K of the others in class order; rows with more than 4 evaluation classes move the last
  auxiliary classes over; reference = the first sequence by name (:func:`simitate_split`). Only
  five example sequences exist here (one per basic motion), so :func:`regenerable` marks these
  cells *not regenerated* unless a full real Simitate tree is opened.

CPU recipe (profiles ``smoke``/``default``): :func:`recipe_search` picks trunk, image size and
epochs on held-out auxiliary classes; :func:`epochs_search` then measures the epochs again at
smaller auxiliary sets (a random-init trunk overfits 3 or 7 classes within a few epochs), and
``RunSettings.epochs_by_auxiliary`` applies that choice by the number of auxiliary classes.

Model selection never sees an evaluation class: the final epoch, or (``selection="val"``) the best
one-shot accuracy on auxiliary classes held out by
:func:`~thesis_lib.data.one_shot.carve_validation_classes`; where too few auxiliary classes remain
the final epoch is used and the result says so.
"""

from __future__ import annotations

import dataclasses
import re
import time
from dataclasses import dataclass, field
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from ..data import one_shot as protocols
from ..data import splits
from ..data.one_shot import OneShotSplit
from ..training.classification import mean_std
from ..training.metric_learning import MetricLearningConfig, OneShotRunResult
from .base import Cell, RowSpec, percent
from .selection import one_standard_error_choice

METHODS = ("sl_dml", "skeleton_dml")
#: The loss recipe of each method (§5.3.4, §5.4.4, §5.5.1).
RECIPES: dict[str, dict[str, Any]] = {
    "sl_dml": {"metric_loss": "triplet_margin", "miner": "multi_similarity", "alpha": 0.5, "beta": 0.5},
    "skeleton_dml": {"metric_loss": "multi_similarity", "miner": "multi_similarity", "alpha": 1.0, "beta": 1.0},
}
#: The representation of each method.
METHOD_REPRESENTATION = {"sl_dml": "dense", "skeleton_dml": "skeleton_dml"}
SYNTHETIC_NOTE = "synthetic stand-in: checks the pipeline, reproduces nothing"


@dataclass(frozen=True)
class OneShotSpec(RowSpec):
    """One cell of a Chapter-5 table and how to train and evaluate it.

    ``protocol``: ``utd_reduction`` (Table 5.3), ``utd_inter_joint`` (5.4, ``inter_joint_row``),
    ``utd_inter_modal`` (5.5), ``ntu`` (5.1, 5.2, 5.7-5.10), ``simitate`` (5.6).
    ``None`` in a training field means the method's recipe.
    """

    column: str = "Accuracy"
    dataset: str = "utd_mhad"
    protocol: str = "utd_reduction"
    modality: str = "skeleton"  # skeleton | inertial | fused | mocap (training modality)
    evaluation_modality: str | None = None  # inter-modal only
    method: str = "sl_dml"
    representation: str | None = None  # None: the method's; else any representations kind
    n_auxiliary: int | None = None
    n_evaluation: int | None = None
    inter_joint_row: int | None = None
    metric_loss: str | None = None
    miner: str | None = None
    alpha: float | None = None
    beta: float | None = None
    embedding_size: int | None = None
    rotation: bool = False  # Table 5.9 "Rot": random rotations of +-5 degrees

    @property
    def kind(self) -> str:
        return self.representation or METHOD_REPRESENTATION[self.method]

    def run_key(self) -> tuple:
        """Everything that decides the training run: cells with the same key share one run
        (e.g. SL-DML with 100 auxiliary classes fills Tables 5.1, 5.2, 5.7, 5.8 and 5.10)."""
        skip = {"table", "row", "column"}
        recipe = RECIPES[self.method]
        values = {f.name: getattr(self, f.name) for f in dataclasses.fields(self) if f.name not in skip}
        values["representation"] = self.kind
        for k in ("metric_loss", "miner", "alpha", "beta"):
            if values[k] is None:
                values[k] = recipe[k]
        return tuple(sorted(values.items()))

    def label(self) -> str:
        return f"{self.table} {self.row} / {self.column}"


# -- the specs of every table ------------------------------------------------------------------

def _utd_53() -> tuple[OneShotSpec, ...]:
    cols = {"Skl.": "skeleton", "Inertial": "inertial", "Fused": "fused"}
    return tuple(OneShotSpec("5.3", f"{k} train / {27 - k} val", col, modality=mod, n_auxiliary=k,
                             n_evaluation=27 - k)
                 for col, mod in cols.items() for k in protocols.AUXILIARY_SIZES)


def _utd_54() -> tuple[OneShotSpec, ...]:
    names = {"wrist": "Left wrist", "thigh": "Left leg"}  # printed names; the IMU is on the right side
    return tuple(OneShotSpec("5.4", f"{a} train / {e} val, {names[p]}", modality="inertial", protocol="utd_inter_joint",
                             inter_joint_row=i, n_auxiliary=a, n_evaluation=e)
                 for i, (a, e, p) in enumerate(protocols.INTER_JOINT_ROWS))


def _utd_55() -> tuple[OneShotSpec, ...]:
    return tuple(OneShotSpec("5.5", f"{tr.title()} -> {ev.title()} ({rep.title()})", protocol="utd_inter_modal",
                             modality=tr, evaluation_modality=ev, representation=rep)
                 for rep in ("sparse", "dense") for tr, ev in protocols.INTER_MODAL_ROWS)


#: Table 5.6 rows: (auxiliary, evaluation) classes.
SIMITATE_ROWS = ((22, 4), (18, 4), (14, 4), (10, 4), (18, 8), (14, 12), (10, 16))
#: Table 5.6's evaluation classes, one per complexity level (§5.5.2).
SIMITATE_EVALUATION = ("zickzack", "mix", "close", "bring")


def _simitate_56() -> tuple[OneShotSpec, ...]:
    return tuple(OneShotSpec("5.6", f"{a} train / {e} val", dataset="simitate", protocol="simitate", modality="mocap",
                             n_auxiliary=a, n_evaluation=e) for a, e in SIMITATE_ROWS)


NTU_AUXILIARY_SIZES = (20, 40, 60, 80, 100)


def _ntu(table: str, row: str, column: str = "Accuracy", **kw) -> OneShotSpec:
    kw.setdefault("n_auxiliary", 100)
    return OneShotSpec(table, row, column, dataset="ntu120", protocol="ntu", n_evaluation=20, **kw)


def _ntu_tables() -> dict[str, tuple[OneShotSpec, ...]]:
    t51 = tuple(_ntu("5.1", str(k), "SL-DML (α, β = 0.5)", n_auxiliary=k) for k in NTU_AUXILIARY_SIZES)
    miners = {"Triplet Margin [SKP15]": "triplet_margin", "Multi Similarity [Wan+19b]": "multi_similarity"}
    t52 = tuple(_ntu("5.2", f"{name}, α={a}, β={b}", miner=m, alpha=a, beta=b)
                for name, m in miners.items() for a, b in ((1.0, 0.0), (0.0, 1.0), (0.5, 0.5)))
    t57 = (_ntu("5.7", "SL-DML (ours)"), _ntu("5.7", "Skeleton-DML (ours)", method="skeleton_dml"))
    t58 = tuple(_ntu("5.8", str(k), col, method=m, n_auxiliary=k)
                for col, m in (("SL-DML", "sl_dml"), ("Skeleton-DML", "skeleton_dml")) for k in NTU_AUXILIARY_SIZES)
    losses = {"MS": "multi_similarity", "TM": "triplet_margin"}
    t59 = tuple(_ntu("5.9", f"{name} ({tr}, {ls})", str(size), method=m, metric_loss=losses[ls],
                     embedding_size=size, rotation=tr == "Rot")
                for name, m in (("SL-DML", "sl_dml"), ("Skeleton-DML", "skeleton_dml"))
                for tr in ("None", "Rot") for ls in ("MS", "TM") for size in (128, 256, 512))
    from ..representations import TABLE_5_10_KINDS

    t510 = tuple(_ntu("5.10", row, method="sl_dml" if row == "SL-DML" else "skeleton_dml", representation=kind)
                 for row, kind in TABLE_5_10_KINDS.items())
    return {"5.1": t51, "5.2": t52, "5.7": t57, "5.8": t58, "5.9": t59, "5.10": t510}


#: Every spec by table, in the thesis' row order.
TABLE_SPECS: dict[str, tuple[OneShotSpec, ...]] = {"5.3": _utd_53(), "5.4": _utd_54(), "5.5": _utd_55(),
                                                  "5.6": _simitate_56(), **_ntu_tables()}
TABLES = ("5.1", "5.2", "5.3", "5.4", "5.5", "5.6", "5.7", "5.8", "5.9", "5.10")
#: The dataset of each table.
TABLE_DATASET = {t: TABLE_SPECS[t][0].dataset for t in TABLES}
#: Table 5.9 trains for 200 epochs in the thesis (twice the others).
EPOCH_FACTOR = {"5.9": 2}


def specs(tables: Sequence[str], *, rows: int | None = None,
          columns: Mapping[str, Sequence[str]] | None = None) -> list[OneShotSpec]:
    """The specs of ``tables``: the first ``rows`` rows of each (None: all), ``columns[table]``
    only those columns."""
    out = []
    for t in tables:
        if t not in TABLE_SPECS:
            raise KeyError(f"no Chapter-5 table {t!r}; known: {TABLES}")
        names = list(dict.fromkeys(s.row for s in TABLE_SPECS[t]))
        names = set(names if rows is None else names[:rows])
        keep = None if columns is None else columns.get(t)
        out += [s for s in TABLE_SPECS[t] if s.row in names and (keep is None or s.column in keep)]
    return out


# -- splits -------------------------------------------------------------------------------------

def utd_arrays(dataset) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(labels, subjects, trials)`` of an opened UTD-MHAD dataset (trial = the replication column)."""
    m = dataset.meta
    return np.asarray(m["label"]), np.asarray(m["subject"]), np.asarray(m["replication"])


def ntu_split(dataset, n_auxiliary: int = 100) -> OneShotSplit:
    """The NTU-120 one-shot split of an opened dataset (real: the official exemplars by name).

    A synthetic stand-in has no official file names; its references are the samples that match
    the exemplar rule (camera 3, performer 8, replication 1, setup 1 or 18) where it has one,
    else the first sample of the class (``info["reference"]`` says which).
    """
    labels = np.asarray(dataset.meta["label"])
    if "name" in dataset.meta and dataset.source == "real":
        s = splits.ntu120_one_shot(dataset.meta["name"], n_auxiliary)
        refs, rule = np.asarray(s.references), "official exemplars S001/S018 C003 P008 R001"
        aux, ev, train, queries = s.auxiliary_classes, s.classes, s.train, s.test
    else:
        ev = tuple(a - 1 for a in splits.NTU120_ONE_SHOT_ACTIONS)
        others = tuple(c for c in range(splits.NTU120_N_CLASSES) if c not in ev)
        if not 1 <= n_auxiliary <= len(others):
            raise ValueError(f"n_auxiliary must be in 1..{len(others)}, not {n_auxiliary}")
        aux = others[:n_auxiliary]
        m = dataset.meta
        refs, exact = [], 0
        for c in ev:
            members = np.flatnonzero(labels == c)
            if not len(members):
                raise ValueError(f"the stand-in has no sample of evaluation class A{c + 1}")
            setup = 1 if c + 1 < 60 else 18
            hit = members[(m["camera"][members] == 3) & (m["subject"][members] == 8)
                          & (m["replication"][members] == 1) & (m["setup"][members] == setup)]
            exact += bool(len(hit))
            refs.append(int(hit[0] if len(hit) else members[0]))
        refs = np.array(refs, dtype=np.int64)
        is_q = np.isin(labels, ev)
        is_q[refs] = False
        train, queries = np.flatnonzero(np.isin(labels, aux)), np.flatnonzero(is_q)
        rule = f"exemplar rule matched for {exact} of 20 classes, else the first sample of the class"
    split = OneShotSplit(f"ntu120_one_shot_aux{n_auxiliary}", auxiliary=np.asarray(train, np.int64),
                         queries=np.asarray(queries, np.int64), references=np.asarray(refs, np.int64),
                         auxiliary_classes=tuple(int(c) for c in aux), evaluation_classes=tuple(int(c) for c in ev),
                         info={"reference": rule, "rule": "first K auxiliary actions (ascending id)"})
    split.check(labels)
    return split


def ntu_protocol_rows(statistics, sizes: Sequence[int] = NTU_AUXILIARY_SIZES) -> list[list]:
    """``[auxiliary classes, auxiliary samples, queries, references]`` of the official protocol,
    exact from the NTU-120 sample statistics (``ntu_statistics.load_statistics``)."""
    rows = []
    for k in sizes:
        s = splits.ntu120_one_shot(statistics, k)
        rows.append([k, len(s.train), len(s.test), len(s.references)])
    return rows


def _plain(name: str) -> str:
    name = str(name).lower().strip()
    return name[len("synthetic "):] if name.startswith("synthetic ") else name


def simitate_split(labels, names, class_names: Sequence[str], n_auxiliary: int, n_evaluation: int) -> OneShotSplit:
    """Table 5.6: evaluation classes zickzack, mix, close, bring plus, for more than 4, the last
    auxiliary classes moved over; auxiliary the first ``n_auxiliary`` remaining classes in class
    order; reference of a class = its first sequence by name (§5.5.2)."""
    y = np.asarray(labels)
    names = np.asarray(names, dtype=str)
    plain = [_plain(c) for c in class_names]
    missing = [c for c in SIMITATE_EVALUATION if c not in plain]
    if missing:
        raise ValueError(f"Simitate classes {missing} are absent (classes: {list(class_names)})")
    fixed = [plain.index(c) for c in SIMITATE_EVALUATION]
    others = [c for c in range(len(class_names)) if c not in fixed and (y == c).any()]
    moved = n_evaluation - len(fixed)
    if moved < 0 or n_auxiliary + moved > len(others):
        raise ValueError(f"{n_auxiliary} auxiliary / {n_evaluation} evaluation classes need "
                         f"{n_auxiliary + n_evaluation} classes; the data has {len(others) + len(fixed)}")
    ev = tuple(fixed + (others[len(others) - moved:] if moved else []))
    aux = tuple(others[:n_auxiliary])
    refs = []
    for c in ev:
        members = np.flatnonzero(y == c)
        if not len(members):
            raise ValueError(f"no sequence of class {class_names[c]!r}")
        refs.append(int(members[np.argsort(names[members], kind="stable")[0]]))
    refs = np.array(refs, dtype=np.int64)
    is_q = np.isin(y, ev)
    is_q[refs] = False
    split = OneShotSplit(f"simitate_one_shot_aux{n_auxiliary}_eval{n_evaluation}",
                         auxiliary=np.flatnonzero(np.isin(y, aux)).astype(np.int64),
                         queries=np.flatnonzero(is_q).astype(np.int64), references=refs, auxiliary_classes=aux,
                         evaluation_classes=ev, auxiliary_modality="mocap", evaluation_modality="mocap",
                         info={"reference": "first sequence by name"})
    split.check(y)
    return split


def record_names(dataset) -> np.ndarray:
    """Sample names of an opened dataset (``meta["name"]`` or each record's primary name)."""
    if "name" in dataset.meta:
        return np.asarray(dataset.meta["name"], dtype=str)
    return np.array([dataset.records[i].primary.name for i in range(len(dataset))], dtype=str)


def cap_per_class(dataset, per_class: int | None, *, keep=()):
    """The dataset reduced to ``per_class`` samples of every class (profile budgets): the samples
    in ``keep`` (e.g. the one-shot references) first, then the lowest indices. ``None``: unchanged.

    Returns a :class:`~thesis_lib.data.registry.Dataset` over the kept records (a synthetic
    stand-in generates only those) with the same metadata columns, source and class names.
    """
    if per_class is None:
        return dataset
    y = np.asarray(dataset.labels)
    keep = set(int(i) for i in keep)
    chosen = []
    for c in np.unique(y):
        members = np.flatnonzero(y == c)
        first = [int(i) for i in members if int(i) in keep]
        rest = [int(i) for i in members if int(i) not in keep]
        chosen += (first + rest)[:max(int(per_class), len(first))]
    idx = np.sort(np.array(chosen, dtype=np.int64))
    note = "; ".join(x for x in (dataset.note, f"capped at {per_class} samples per class") if x)
    return dataclasses.replace(dataset, records=[dataset.records[int(i)] for i in idx],
                               meta={k: np.asarray(v)[idx] for k, v in dataset.meta.items()}, note=note)


def utd_references(dataset) -> np.ndarray:
    """Indices of every ``s1_t1`` sample (the UTD-MHAD one-shot references, §5.5.2)."""
    _, s, t = utd_arrays(dataset)
    return np.flatnonzero((s == protocols.REFERENCE[0]) & (t == protocols.REFERENCE[1]))


def regenerable(spec: OneShotSpec, dataset) -> tuple[bool, str]:
    """Whether ``spec`` can be run on ``dataset`` and, if not, why.

    Table 5.6 is not regenerated from the synthetic stand-in: only five example sequences of
    Simitate exist here (one per basic motion), so no class has a query; a stand-in would be
    presented where the thesis measured real motion capture.
    """
    if spec.dataset == "simitate" and dataset.source != "real":
        return False, ("not regenerated: only 5 real Simitate example sequences exist (one per basic motion, "
                       "no full category/class/person tree), the protocol needs 26 classes with several "
                       "sequences each")
    return True, ""


def split_for(spec: OneShotSpec, dataset) -> OneShotSplit:
    """The one-shot split of ``spec`` on an opened dataset."""
    if spec.protocol == "utd_reduction":
        return protocols.auxiliary_reduction(*utd_arrays(dataset), spec.n_auxiliary, modality=spec.modality)
    if spec.protocol == "utd_inter_joint":
        return protocols.inter_joint_row(*utd_arrays(dataset), spec.inter_joint_row)
    if spec.protocol == "utd_inter_modal":
        return protocols.inter_modal(*utd_arrays(dataset), spec.modality, spec.evaluation_modality)
    if spec.protocol == "ntu":
        return ntu_split(dataset, spec.n_auxiliary)
    if spec.protocol == "simitate":
        return simitate_split(dataset.labels, record_names(dataset), dataset.class_names, spec.n_auxiliary,
                              spec.n_evaluation)
    raise ValueError(f"unknown protocol {spec.protocol!r}")


# -- images -------------------------------------------------------------------------------------

def render_params(kind: str, size: int) -> dict:
    """Renderer parameters for an image of about ``size`` px along time (resized to square later)."""
    if kind == "sparse":
        return {"height": size, "width": size, "reduce": True}
    if kind == "skeleton_dml":
        return {"length": 3 * max(1, round(size / 3))}
    if kind in ("dense", "tssi", "skepxels", "skelemotion_magnitude", "skelemotion_orientation", "skelemotion_fusion"):
        return {"width": size}
    raise ValueError(f"no one-shot image parameters for representation {kind!r}")


def modality_sample(record, modality: str, fused_scaling: str = "whole_image", inertial_scaling: str = "whole_image"):
    """The sample of one record that a modality's image is drawn from; ``fused`` is
    S_fused = (S_imu | S_skl) with both resampled to the shorter (the skeleton's) length (§5.5.3),
    each part first scaled as ``fused_scaling`` asks (:mod:`thesis_lib.representations.scaling`;
    the thesis's ``whole_image`` leaves the skeleton about 1 % of the colour range in UTD-MHAD).
    ``inertial_scaling`` is that of the inertial images (:data:`INERTIAL_SCALINGS`): the thesis's
    ``whole_image``, or ``per_sensor`` (accelerometer and gyroscope each to [0, 1] first,
    :mod:`thesis_lib.representations.sensor_scaling`); the fused images keep their IMU part as it is."""
    if modality == "fused":
        from ..representations.fusion import fuse_samples
        from ..representations.scaling import scale_parts

        return fuse_samples(scale_parts([record["inertial"], record["skeleton"]], fused_scaling), length="min")
    if inertial_scaling not in INERTIAL_SCALINGS:
        raise ValueError(f"inertial scaling must be one of {INERTIAL_SCALINGS}, not {inertial_scaling!r}")
    sample = record[modality] if modality in record else record.primary
    if modality == "inertial" and inertial_scaling == "per_sensor":
        from ..representations.sensor_scaling import per_sensor

        return per_sensor(sample)
    return sample


INERTIAL_SCALINGS = ("whole_image", "per_sensor")  # the thesis's; each IMU sensor to [0, 1] first


class _Images:
    """An indexable of rendered H x W x 3 uint8 images (only the rendered indices exist)."""

    def __init__(self, store: dict[int, np.ndarray], n: int):
        self._store, self._n = store, n

    def __len__(self) -> int:
        return self._n

    def __getitem__(self, i) -> np.ndarray:
        return self._store[int(i)]


class ImageBank:
    """Rendered images by (modality, representation, size), built once per opened dataset.

    Only the indices a split uses are rendered (a synthetic stand-in is generated on access),
    and kept at their rendered shape: the DataModule resizes them (nearest) to the square input.
    """

    def __init__(self, dataset):
        self.dataset = dataset
        self._store: dict[tuple, dict[int, np.ndarray]] = {}

    def images(self, modality: str, kind: str, size: int, indices, fused_scaling: str = "whole_image",
               inertial_scaling: str = "whole_image") -> _Images:
        from ..representations import render

        # each scaling changes one modality's images; keying the others by it would render them twice
        scaling = {"fused": fused_scaling, "inertial": inertial_scaling}.get(modality)
        store = self._store.setdefault((modality, kind, int(size), scaling), {})
        params = render_params(kind, size)
        for i in np.unique(np.asarray(indices, dtype=np.int64)):
            if int(i) not in store:
                sample = modality_sample(self.dataset.records[int(i)], modality, fused_scaling, inertial_scaling)
                store[int(i)] = render(kind, sample, **params)
        return _Images(store, len(self.dataset))


# -- training ------------------------------------------------------------------------------------

@dataclass(frozen=True)
class RunSettings:
    """How a profile trains: the base configuration (trunk, optimiser, epochs, ...) and the rest."""

    config: MetricLearningConfig
    image_size: int = 64
    val_classes: int = 0  # auxiliary classes held out for selection="val"
    epoch_factor: Mapping[str, float] = field(default_factory=lambda: dict(EPOCH_FACTOR))
    keep_embeddings: bool = True  # keep the first seed's evaluation embeddings (UMAP figures)
    fused_scaling: str = "whole_image"  # how the fused image's parts are scaled (representations.scaling)
    inertial_scaling: str = "whole_image"  # how the inertial images' sensors are scaled (INERTIAL_SCALINGS)
    # image size by *training* modality where it differs from ``image_size`` (e.g. the 50 Hz IMU's
    # images, which lose their time detail at the skeleton's 32 px: :func:`image_size_search`)
    modality_image_size: Mapping[str, int] = field(default_factory=dict)
    # epochs by training modality and auxiliary-set size, where they differ from ``config.max_epochs``:
    # ``{modality: {K: epochs}}``, measured at K training classes (:func:`epochs_search`); a run with n
    # auxiliary classes takes the entry of the smallest K >= n, and none above the largest K
    epochs_by_auxiliary: Mapping[str, Mapping[int, int]] = field(default_factory=dict)

    def image_size_for(self, modality: str) -> int:
        """The square input size of a run that trains on ``modality``'s images."""
        return int(self.modality_image_size.get(modality, self.image_size))

    def epochs_for(self, modality: str, n_auxiliary: int | None) -> int:
        """The epochs of a run on ``n_auxiliary`` classes of ``modality`` (None: every class of the
        dataset, as Table 5.5): the measured entry nearest at or above ``n_auxiliary``, else the base's."""
        table = {int(k): int(v) for k, v in self.epochs_by_auxiliary.get(modality, {}).items()}
        at_or_above = [k for k in table if n_auxiliary is not None and k >= int(n_auxiliary)]
        return table[min(at_or_above)] if at_or_above else int(self.config.max_epochs)


def lite_trunk(arch: str = "efficientnet_lite0", weights_path: str | None = "imagenet") -> Callable:
    """A trunk factory: an EfficientNet-Lite feature extractor (1280-d), ImageNet weights from its
    wheel by default, taking [0, 1] images and applying the Lite input normalisation itself
    (use it with ``MetricLearningConfig(normalize=False)``)."""
    def build():
        import torch
        from torch import nn

        from ..models import efficientnet_lite as lite
        from ..models.cnn import efficientnet

        net = efficientnet(2, arch, weights_path)

        class LiteFeatures(nn.Module):
            def __init__(self):
                super().__init__()
                self.net = net
                self.register_buffer("mean", torch.tensor(lite.INPUT_MEAN).view(1, 3, 1, 1))
                self.register_buffer("std", torch.tensor(lite.INPUT_STD).view(1, 3, 1, 1))

            def forward(self, x):
                return self.net.forward_features((x - self.mean) / self.std)

        return LiteFeatures()

    build.__name__ = f"{arch}{'_imagenet' if weights_path == 'imagenet' else ''}"
    return build


def trunk_from(name: str, weights_path: str | None = None):
    """``(trunk, weights_path, normalize)`` for a trunk name: ``efficientnet_lite0/1/2`` (the
    wheel's ImageNet weights where ``weights_path`` is ``"imagenet"``) or a torchvision model name
    (``resnet18``; random init, or a local state dict), or ``resnet18_small_input`` (its 32 px stem,
    :mod:`thesis_lib.models.small_input_resnet`)."""
    if name.startswith("efficientnet_lite"):
        return lite_trunk(name, weights_path), None, False
    if name == "resnet18_small_input":  # random init only: no such weights exist
        if weights_path is not None:
            raise ValueError("resnet18_small_input has no pretrained weights (weights_path must be null)")
        from ..models.small_input_resnet import resnet18_small_input

        return resnet18_small_input, None, True
    return name, weights_path, True


def describe(config: MetricLearningConfig) -> str:
    """The trunk of a configuration as written into results, e.g. ``resnet18 (random)``."""
    from ..models.embedder import describe_trunk

    return describe_trunk(config.trunk, config.weights_path)


#: The loss fields a spec may set over its method's (``RECIPES``); a CPU ``Recipe`` may not.
SPEC_LOSS_FIELDS = ("metric_loss", "miner", "alpha", "beta")


def selection_summary(selection: str) -> str:
    """A run's selection without its epoch numbers, which differ by run: "final epoch (10), batch-norm
    statistics recomputed ..., one-shot on the trunk features" -> "final epoch, batch-norm ..."."""
    return re.sub(r" \([^)]*\)", "", selection)


def spec_config(spec: OneShotSpec, settings: RunSettings, seed: int) -> MetricLearningConfig:
    """The run configuration of one spec: the profile's base, the method's recipe, the spec's overrides."""
    recipe = dict(RECIPES[spec.method])
    for k in SPEC_LOSS_FIELDS:
        if getattr(spec, k) is not None:
            recipe[k] = getattr(spec, k)
    cfg = settings.config
    changes: dict[str, Any] = {**recipe, "seed": int(seed), "image_size": settings.image_size_for(spec.modality)}
    if spec.embedding_size is not None:
        changes["embedding_size"] = int(spec.embedding_size)
    epochs = settings.epochs_for(spec.modality, spec.n_auxiliary)
    factor = settings.epoch_factor.get(spec.table, 1)
    if factor != 1 or epochs != cfg.max_epochs:
        changes["max_epochs"] = max(1, int(round(epochs * factor)))
    return dataclasses.replace(cfg, **changes)


@dataclass
class SpecResult:
    """One spec over seeds: accuracy in [0, 1] per seed and every run's details."""

    spec: OneShotSpec
    accuracies: list[float]
    runs: list[OneShotRunResult]
    split: OneShotSplit
    source: str
    selection: str
    seconds: float
    embeddings: np.ndarray | None = None  # first seed: references then queries (evaluation modality)
    embedding_labels: np.ndarray | None = None
    n_references: int = 0
    shared_with: OneShotSpec | None = None  # the spec whose run this result repeats

    @property
    def mean(self) -> float:
        return mean_std(self.accuracies)[0]

    @property
    def std(self) -> float:
        return mean_std(self.accuracies)[1]

    @property
    def chance(self) -> float:
        return 1.0 / len(self.split.evaluation_classes)

    @property
    def readouts(self) -> dict[str, list[float]]:
        """One-shot accuracy per seed by read-out (``MetricLearningConfig.report_on``), the cell's first."""
        out: dict[str, list[float]] = {}
        for r in self.runs:
            for layer, acc in r.readouts.items():
                out.setdefault(layer, []).append(acc)
        return out


def _augment(spec: OneShotSpec):
    if not spec.rotation:
        return None
    from ..representations.augment import AIS

    # Table 5.9 "Rot": random rotations of 5 degrees, nothing else (black background of dense images)
    return AIS(max_rotation=5.0, stretch=0.0, perspective=0.0, p=1.0, fill=0)


def fit_spec(spec: OneShotSpec, images, labels, split: OneShotSplit, config: MetricLearningConfig, *,
             eval_images=None, val_split: OneShotSplit | None = None, keep_embeddings: bool = False):
    """One training run of a spec; returns ``(run, embeddings or None)``.

    The embedder is built here (same seed, same initialisation as ``fit_and_evaluate`` would) so
    that its evaluation embeddings can be kept for the UMAP figures.
    """
    import lightning as L

    from ..models.embedder import describe_trunk
    from ..training.metric_learning import build_embedder, embed, fit_and_evaluate, representation

    L.seed_everything(config.seed, workers=True, verbose=False)
    model = build_embedder(config, len(split.auxiliary_classes))
    run = fit_and_evaluate(images, labels, split, config, eval_images=eval_images, val_split=val_split, model=model,
                           augment=_augment(spec))
    run.trunk = describe_trunk(config.trunk, config.weights_path)
    emb = None
    if keep_embeddings:
        idx = np.concatenate([split.references, split.queries])
        emb = embed(representation(model, config.evaluate_on), images if eval_images is None else eval_images, idx,
                    image_size=config.image_size,
                    normalize=config.normalize)
    return run, emb


def run(spec: OneShotSpec, dataset, settings: RunSettings, *, seeds: Sequence[int] = (0,),
        bank: ImageBank | None = None, split: OneShotSplit | None = None) -> SpecResult:
    """Train and evaluate one spec once per seed on an opened dataset (see the module doc)."""
    ok, why = regenerable(spec, dataset)
    if not ok:
        raise ValueError(f"Table {spec.table} {spec.row}: {why}")
    t0 = time.perf_counter()
    bank = bank or ImageBank(dataset)
    split = split or split_for(spec, dataset)
    labels = np.asarray(dataset.labels, dtype=np.int64)
    train_mod = spec.modality
    eval_mod = spec.evaluation_modality or spec.modality
    size = settings.image_size_for(train_mod)  # the inter-modal evaluation images too: one model, one input size
    evaluated = np.concatenate([split.queries, split.references])
    base = dataclasses.replace(settings.config, image_size=size)
    use_val = base.selection == "val" and 1 <= settings.val_classes < len(split.auxiliary_classes) - 1
    runs, accs, emb = [], [], None
    selection = ""
    for i, seed in enumerate(seeds):
        cfg = spec_config(spec, settings, seed)
        fit, val = split, None
        if use_val:
            fit, val = protocols.carve_validation_classes(split, labels, dataset.meta["subject"],
                                                          dataset.meta["replication"], settings.val_classes, seed)
        elif cfg.selection == "val":
            cfg = dataclasses.replace(cfg, selection="last")
        needed = np.concatenate([fit.auxiliary] + ([val.queries, val.references] if val is not None else []))
        # the training modality's images serve evaluation too, except in the inter-modal protocol
        scaling = settings.fused_scaling, settings.inertial_scaling
        images = bank.images(train_mod, spec.kind, size, needed if eval_mod != train_mod else
                             np.concatenate([needed, evaluated]), *scaling)
        eval_images = bank.images(eval_mod, spec.kind, size, evaluated, *scaling) if eval_mod != train_mod else None
        r, e = fit_spec(spec, images, labels, fit, cfg, eval_images=eval_images, val_split=val,
                        keep_embeddings=settings.keep_embeddings and i == 0)
        runs.append(r)
        accs.append(r.accuracy)
        selection = selection_summary(r.selection)
        if e is not None:
            emb = e
    return SpecResult(spec, accs, runs, split, dataset.source, selection, time.perf_counter() - t0, emb,
                      labels[np.concatenate([split.references, split.queries])], len(split.references))


def run_specs(spec_list: Sequence[OneShotSpec], dataset, settings: RunSettings, *, seeds_for: Callable[[OneShotSpec], Sequence[int]],
              bank: ImageBank | None = None, desc: str = "Chapter 5") -> dict[OneShotSpec, SpecResult]:
    """Run specs, each distinct training run once (:meth:`OneShotSpec.run_key`), with terminal progress.

    A spec that shares its run with an earlier one gets that result (its cell notes which)."""
    from ..progress import steps, terminal

    bank = bank or ImageBank(dataset)
    by_key: dict[tuple, SpecResult] = {}
    out: dict[OneShotSpec, SpecResult] = {}
    todo = []
    for s in spec_list:
        k = (s.run_key(), tuple(seeds_for(s)))
        if k not in by_key:
            by_key[k] = None
            todo.append((s, k))
    for s, k in steps(todo, desc, label=lambda sk: sk[0].label()):
        res = run(s, dataset, settings, seeds=seeds_for(s), bank=bank)
        by_key[k] = res
        terminal(f"  {s.label()}: {percent(res.mean):.1f} ± {percent(res.std):.1f} % ({len(res.accuracies)} seeds, "
                 f"{res.seconds:.0f} s, {res.source})")
    for s in spec_list:
        res = by_key[(s.run_key(), tuple(seeds_for(s)))]
        out[s] = res if res.spec == s else dataclasses.replace(res, spec=s, shared_with=res.spec)
    return out


def has_class_choice(spec: OneShotSpec) -> bool:
    """Whether ``spec``'s classes are one choice among several, which random draws can vary: Table 5.3's
    K auxiliary actions, and the Table 5.4 rows that take 6 of the 21 wrist actions. Table 5.4's other
    rows (every action of both placements) and Table 5.5 (every action) have none."""
    if spec.protocol == "utd_reduction":
        return True
    if spec.protocol == "utd_inter_joint":
        n_aux, n_eval, placement = protocols.INTER_JOINT_ROWS[spec.inter_joint_row]
        other = "thigh" if placement == "wrist" else "wrist"
        return (n_aux < len(protocols.PLACEMENT_CLASSES[placement])
                or n_eval < len(protocols.PLACEMENT_CLASSES[other]))
    return False


def draw_split(spec: OneShotSpec, dataset, draw: int) -> OneShotSplit:
    """``spec``'s split with its class choice drawn at random (``numpy.random.default_rng(draw)``): Table
    5.3's K auxiliary actions (``random_class_split``), or Table 5.4's 6 of the 21 wrist actions."""
    if not has_class_choice(spec):
        raise ValueError(f"Table {spec.table} {spec.row} has no class choice to draw (every class of its protocol is used)")
    if spec.protocol == "utd_reduction":
        return protocols.random_class_split(*utd_arrays(dataset), spec.n_auxiliary, int(draw), modality=spec.modality)
    return protocols.inter_joint_row(*utd_arrays(dataset), spec.inter_joint_row, seed=int(draw))


def class_draws(spec: OneShotSpec, dataset, settings: RunSettings, draws: Sequence[int], *, seed: int = 0,
                bank: ImageBank | None = None) -> SpecResult:
    """``spec`` with its classes drawn at random once per draw seed (:func:`draw_split`), one training
    seed each: the spread over class choices. Only the cell's read-out is scored (no ``report_on``)."""
    bank = bank or ImageBank(dataset)
    plain = dataclasses.replace(settings, keep_embeddings=False,
                                config=dataclasses.replace(settings.config, report_on=()))
    accs, runs, t0 = [], [], time.perf_counter()
    for d in draws:
        split = draw_split(spec, dataset, d)
        r = run(spec, dataset, plain, seeds=(seed,), bank=bank, split=split)
        accs += r.accuracies
        runs += r.runs
    return SpecResult(spec, accs, runs, split, dataset.source, "; ".join(dict.fromkeys(selection_summary(r.selection) for r in runs)),
                      time.perf_counter() - t0)


def draw_specs(tables: Sequence[str], columns: Sequence[str], *, rows: int | None = None) -> list[OneShotSpec]:
    """The cells of ``tables`` in ``columns`` that have a class choice (:func:`has_class_choice`)."""
    return [s for s in specs(tables, rows=rows) if s.column in columns and has_class_choice(s)]


# -- recipe search (CPU profiles) -----------------------------------------------------------------

@dataclass(frozen=True)
class Recipe:
    """A candidate CPU recipe: trunk (and its weights), image size, epochs, other config fields."""

    name: str
    trunk: str | None = None  # None: the base's trunk (and weights)
    weights_path: str | None = None
    image_size: int = 32
    epochs: int = 3
    fields: Mapping[str, Any] = field(default_factory=dict)  # MetricLearningConfig fields (lr, precision, ...)

    def __post_init__(self):
        # the loss belongs to the method (spec_config lays RECIPES[method] and the spec over the recipe's
        # fields), so a recipe's loss field would be replaced without a word: refuse it instead
        loss = sorted(set(self.fields) & set(SPEC_LOSS_FIELDS))
        if loss:
            raise ValueError(f"recipe {self.name!r}: {', '.join(loss)} belong(s) to the method and the spec "
                             f"(OneShotSpec), not to a recipe, which would have them replaced by the method's")

    def settings(self, base: RunSettings) -> RunSettings:
        """``base`` with this recipe's trunk, size, epochs and fields."""
        changes: dict[str, Any] = {"max_epochs": int(self.epochs), **dict(self.fields)}
        if self.trunk is not None:
            changes["trunk"], changes["weights_path"], changes["normalize"] = trunk_from(self.trunk, self.weights_path)
        cfg = dataclasses.replace(base.config, **changes)
        return dataclasses.replace(base, config=cfg, image_size=int(self.image_size))

    @classmethod
    def from_params(cls, entry: Mapping[str, Any]) -> "Recipe":
        """From a ``recipes`` entry of the parameters: name, trunk, weights_path, image_size, epochs, rest = fields."""
        entry = dict(entry)
        known = {k: entry.pop(k) for k in ("trunk", "weights_path", "image_size", "epochs") if k in entry}
        return cls(str(entry.pop("name")), **known, fields=entry)


@dataclass
class SearchResult:
    recipe: Recipe
    accuracies: list[float]  # one-shot accuracy on the held-out auxiliary classes, one per draw, in [0, 1]
    seconds: float
    trunk: str
    chance: float

    @property
    def mean(self) -> float:
        return mean_std(self.accuracies)[0]

    @property
    def std(self) -> float:
        return mean_std(self.accuracies)[1]


def search_spec() -> OneShotSpec:
    """The spec whose auxiliary classes the recipe search splits: Table 5.3's largest auxiliary
    set (actions 1-23, skeleton). Its 4 evaluation classes (24-27) are never seen. The rows with
    fewer auxiliary classes evaluate some of actions 1-23: for them the *recipe* (trunk, size,
    epochs; no model) was chosen on classes they evaluate, a weaker separation that the notebook
    states. No smaller auxiliary set leaves enough classes to hold out."""
    return next(s for s in specs(["5.3"]) if s.n_auxiliary == 23 and s.column == "Skl.")


def recipe_search(spec: OneShotSpec, dataset, settings: RunSettings, recipes: Sequence[Recipe], *,
                  val_classes: int, draws: Sequence[int] = (0,), bank: ImageBank | None = None,
                  desc: str | None = None, always_held_out: Sequence[int] = ()) -> list[SearchResult]:
    """Each recipe trained on ``spec``'s auxiliary classes less ``val_classes`` held-out ones, and
    scored one-shot on those (reference rule as the protocol's), once per held-out draw
    (``always_held_out``: classes held out in every draw, the rest drawn).

    Only auxiliary classes are used: the evaluation classes of every Table 5.3-5.5 row stay unseen,
    so the best recipe can be chosen here and then run on them once. Final epoch, no selection.
    """
    from ..progress import steps

    bank = bank or ImageBank(dataset)
    labels = np.asarray(dataset.labels, dtype=np.int64)
    split = split_for(spec, dataset)
    out = []
    for recipe in steps(recipes, desc or f"Recipe search ({spec.label()})", label=lambda r: r.name):
        s = recipe.settings(settings)
        accs, t0 = [], time.perf_counter()
        for d in draws:
            _, val = protocols.carve_validation_classes(split, labels, dataset.meta["subject"],
                                                        dataset.meta["replication"], val_classes, int(d),
                                                        always=always_held_out)
            images = bank.images(spec.modality, spec.kind, s.image_size_for(spec.modality),
                                 np.concatenate([val.auxiliary, val.queries, val.references]), s.fused_scaling,
                                 s.inertial_scaling)
            # final epoch, and no read-outs beside the one compared (they are for the tables' report)
            cfg = dataclasses.replace(spec_config(spec, s, s.config.seed), selection="last", report_on=())
            run_, _ = fit_spec(spec, images, labels, val, cfg)  # val: auxiliary = the rest, evaluation = held out
            accs.append(run_.accuracy)
        out.append(SearchResult(recipe, accs, time.perf_counter() - t0, describe(s.config), 1.0 / val_classes))
    return out


def fused_scaling_search(dataset, settings: RunSettings, *, val_classes: int, draws: Sequence[int] = (0,),
                         bank: ImageBank | None = None) -> dict[str, SearchResult]:
    """Each fused scaling (:data:`~thesis_lib.representations.scaling.FUSED_SCALINGS`) with ``settings``'
    recipe, on the search's validation classes (``search_spec``'s auxiliary actions less ``val_classes``,
    fused images): the measurement behind the profiles' ``fused_scaling``."""
    from ..representations.scaling import FUSED_SCALINGS

    spec = dataclasses.replace(search_spec(), modality="fused")
    recipe = Recipe("chosen recipe", image_size=settings.image_size, epochs=settings.config.max_epochs)
    return {sc: recipe_search(spec, dataset, dataclasses.replace(settings, fused_scaling=sc), [recipe],
                              val_classes=val_classes, draws=draws, bank=bank)[0] for sc in FUSED_SCALINGS}


SCALING_HEADER = ("scaling", "validation accuracy", "std over draws", "per draw", "chance", "seconds")


def inertial_scaling_search(dataset, settings: RunSettings, *, val_classes: int, draws: Sequence[int] = (0,),
                            bank: ImageBank | None = None) -> dict[str, SearchResult]:
    """Each inertial scaling (:data:`INERTIAL_SCALINGS`) with ``settings``' recipe on inertial images
    of the search's auxiliary actions, every draw holding out the thigh-IMU ones among them (22, 23)
    beside ``val_classes - 2`` drawn wrist actions: every evaluation set of Tables 5.3 and 5.4 holds
    thigh actions (24-27), and the accelerometer that this scaling changes tells them apart, so a
    validation of wrist actions alone cannot see it. The measurement behind ``inertial_scaling``."""
    spec = dataclasses.replace(search_spec(), modality="inertial")
    thigh = [c for c in split_for(spec, dataset).auxiliary_classes if c in protocols.PLACEMENT_CLASSES["thigh"]]
    recipe = Recipe("chosen recipe", image_size=settings.image_size_for("inertial"), epochs=settings.config.max_epochs)
    plain = dataclasses.replace(settings, modality_image_size={})  # the recipe's image size is the inertial one
    return {sc: recipe_search(spec, dataset, dataclasses.replace(plain, inertial_scaling=sc), [recipe],
                              val_classes=val_classes, draws=draws, bank=bank, always_held_out=thigh)[0]
            for sc in INERTIAL_SCALINGS}


def best_inertial_scaling(results: Mapping[str, SearchResult]) -> str:
    """The thesis's ``whole_image`` unless ``per_sensor`` leads by more than one paired standard error
    (:func:`~thesis_lib.experiments.selection.one_standard_error_choice`, first listed = the thesis's)."""
    names = list(INERTIAL_SCALINGS)
    return names[one_standard_error_choice([results[n].accuracies for n in names])]


def image_size_search(dataset, settings: RunSettings, sizes: Sequence[int], *, modality: str = "inertial",
                      val_classes: int, draws: Sequence[int] = (0,),
                      bank: ImageBank | None = None) -> dict[int, SearchResult]:
    """``settings``' recipe at each image size on ``modality``'s images of the search's validation
    classes (``search_spec``'s auxiliary actions less ``val_classes``): the measurement behind the
    profiles' ``modality_image_size`` (the recipe search itself runs on skeleton images)."""
    spec = dataclasses.replace(search_spec(), modality=modality)
    plain = dataclasses.replace(settings, modality_image_size={})  # the size under test, nothing else
    return {int(n): recipe_search(spec, dataset, plain, [Recipe(f"{n} px", image_size=int(n),
                                                                epochs=settings.config.max_epochs)],
                                  val_classes=val_classes, draws=draws, bank=bank)[0] for n in sizes}


IMAGE_SIZE_HEADER = ("image size (px)", "validation accuracy", "std over draws", "per draw", "chance", "seconds")


def image_size_rows(results: Mapping[int, SearchResult]) -> list[list]:
    """:func:`image_size_search` as a table (%): one row per size, each draw's accuracy beside the mean."""
    return [[n, round(percent(r.mean), 1), round(percent(r.std), 1),
             " / ".join(f"{percent(a):.1f}" for a in r.accuracies), round(percent(r.chance), 1), round(r.seconds, 1)]
            for n, r in results.items()]


def best_image_size(results: Mapping[int, SearchResult]) -> int:
    """The smallest size within one paired standard error of the highest mean validation accuracy
    (the rule of :func:`best_recipe`, smaller sizes being cheaper)."""
    sizes = sorted(results)
    return sizes[one_standard_error_choice([results[n].accuracies for n in sizes])]


def epochs_search(dataset, settings: RunSettings, sizes: Sequence[int], candidates: Sequence[int], *,
                  modalities: Sequence[str] = ("skeleton",), draws: Sequence[int] = (0,),
                  bank: ImageBank | None = None) -> dict[tuple[str, int], dict[int, SearchResult]]:
    """``settings``' recipe for each of ``candidates`` epochs, trained on K of the search's auxiliary
    actions 1-23 and scored one-shot on the other 23 - K, for each K in ``sizes`` and each modality:
    the measurement behind the profiles' ``epochs_by_auxiliary`` (Table 5.3's small auxiliary sets
    train on as few as 3 classes, where the 15 classes of the recipe search say little). Returns
    ``{(modality, K): {epochs: result}}``; only auxiliary actions of the 23/4 row are used."""
    total = search_spec().n_auxiliary
    plain = dataclasses.replace(settings, epochs_by_auxiliary={})  # the epochs under test, nothing else
    out = {}
    for modality in modalities:
        spec = dataclasses.replace(search_spec(), modality=modality)
        for k in sizes:
            if not 2 <= int(k) <= total - 2:
                raise ValueError(f"training sizes must lie in 2..{total - 2} of the {total} auxiliary actions, not {k}")
            recipes = [Recipe(f"{e} ep", image_size=settings.image_size, epochs=int(e)) for e in sorted(candidates)]
            res = recipe_search(spec, dataset, plain, recipes, val_classes=total - int(k), draws=draws, bank=bank,
                                desc=f"Epochs ({modality}, {k} classes train, {total - int(k)} held out)")
            out[(modality, int(k))] = {r.recipe.epochs: r for r in res}
    return out


def best_epochs(results: Mapping[int, SearchResult]) -> int:
    """The fewest epochs within one paired standard error of the highest mean (the rule of
    :func:`best_recipe`, fewer epochs being cheaper and, on small sets, less overfitted)."""
    epochs = sorted(results)
    return epochs[one_standard_error_choice([results[e].accuracies for e in epochs])]


def epochs_rule(results: Mapping[tuple[str, int], Mapping[int, SearchResult]]) -> dict[str, dict[int, int]]:
    """:func:`epochs_search` as the ``epochs_by_auxiliary`` it chooses: ``{modality: {K: epochs}}``."""
    out: dict[str, dict[int, int]] = {}
    for (modality, k), by_epochs in results.items():
        out.setdefault(modality, {})[k] = best_epochs(by_epochs)
    return out


EPOCHS_HEADER = ("modality", "training classes", "held-out classes", "epochs", "validation accuracy",
                 "std over draws", "per draw", "chosen", "chance", "seconds")


def epochs_rows(results: Mapping[tuple[str, int], Mapping[int, SearchResult]]) -> list[list]:
    """:func:`epochs_search` as a table (%): one row per modality, size and epochs, the choice marked."""
    rule = epochs_rule(results)
    total = search_spec().n_auxiliary
    return [[m, k, total - k, e, round(percent(r.mean), 1), round(percent(r.std), 1),
             " / ".join(f"{percent(a):.1f}" for a in r.accuracies), "yes" if rule[m][k] == e else "",
             round(percent(r.chance), 1), round(r.seconds, 1)]
            for (m, k), by_epochs in results.items() for e, r in sorted(by_epochs.items())]


def scaling_rows(results: Mapping[str, SearchResult]) -> list[list]:
    """:func:`fused_scaling_search` or :func:`inertial_scaling_search` as a table (%): one row per
    scaling, each draw's accuracy beside the mean (the draws are paired)."""
    return [[sc, round(percent(r.mean), 1), round(percent(r.std), 1),
             " / ".join(f"{percent(a):.1f}" for a in r.accuracies), round(percent(r.chance), 1), round(r.seconds, 1)]
            for sc, r in results.items()]


SEARCH_HEADER = ("recipe", "trunk", "image", "epochs", "validation accuracy", "std over draws", "per draw", "draws",
                 "chance", "seconds")


def search_rows(results: Sequence[SearchResult]) -> list[list]:
    """The search as a table (%): one row per recipe."""
    return [[r.recipe.name, r.trunk, f"{r.recipe.image_size}px", r.recipe.epochs, round(percent(r.mean), 1),
             round(percent(r.std), 1), " / ".join(f"{percent(a):.1f}" for a in r.accuracies), len(r.accuracies),
             round(percent(r.chance), 1), round(r.seconds, 1)] for r in results]


def best_recipe(results: Sequence[SearchResult]) -> SearchResult:
    """The first listed recipe within one paired standard error of the highest mean validation
    accuracy (:func:`~thesis_lib.experiments.selection.one_standard_error_choice`): a lead smaller
    than the held-out draws' noise does not pick a costlier recipe."""
    return results[one_standard_error_choice([r.accuracies for r in results])]


# -- cells and tables -----------------------------------------------------------------------------

def _note(res: SpecResult) -> str:
    parts = [f"selection: {res.selection}"]
    shared = res.shared_with
    if shared is not None:
        parts.append(f"same run as Table {shared.table} {shared.row} / {shared.column}")
    if res.source == "synthetic":
        parts.append(SYNTHETIC_NOTE)
    return "; ".join(parts)


def cells(results: Mapping[OneShotSpec, SpecResult]) -> list[Cell]:
    """Thesis cells (kind ``result``, unit ``%``, mean and std over seeds)."""
    return [Cell(s.table, s.row, s.column, percent(r.mean), kind="result", unit="%", source=r.source,
                 std=percent(r.std), seeds=len(r.accuracies), note=_note(r)) for s, r in results.items()]


def not_regenerated_rows(spec_list: Sequence[OneShotSpec], dataset) -> list[list]:
    """``[table, row, column, status]`` of specs that cannot be run on ``dataset`` (no cells are written)."""
    return [[s.table, s.row, s.column, regenerable(s, dataset)[1]] for s in spec_list if not regenerable(s, dataset)[0]]


VS_HEADER = ("table", "row", "column", "thesis", "regenerated", "std", "delta", "seeds", "chance", "source",
             "selection", "trunk", "epochs", "seconds")


def vs_thesis(results: Mapping[OneShotSpec, SpecResult], thesis_tables) -> list[list]:
    """Side-by-side rows (%): the printed value, ours, std, the difference, chance level."""
    rows = []
    for s, r in results.items():
        t = thesis_tables.get(s.table)
        printed = t.cell(s.row, s.column) if t is not None else None
        ours = round(percent(r.mean), 1)
        rows.append([s.table, s.row, s.column, printed, ours, round(percent(r.std), 1),
                     None if printed is None else round(ours - printed, 1), len(r.accuracies),
                     round(percent(r.chance), 1), r.source, r.selection, r.runs[0].trunk, r.runs[0].epochs_trained,
                     round(r.seconds, 1)])
    return rows


def readout_header(layers: Sequence[str], chosen: str) -> tuple[str, ...]:
    """The header of :func:`readout_rows`: one column per read-out, the cell's marked."""
    return ("table", "row", "column", "thesis",
            *(f"{layer} (the cell)" if layer == chosen else layer for layer in layers), "seeds", "source")


def readout_layers(results: Mapping[OneShotSpec, SpecResult]) -> list[str]:
    """The read-outs the results were scored on, in order (the cell's first)."""
    return list(dict.fromkeys(layer for r in results.values() for layer in r.readouts))


def readout_rows(results: Mapping[OneShotSpec, SpecResult], thesis_tables, layers: Sequence[str]) -> list[list]:
    """Each cell's trained models read at each of ``layers``: mean one-shot accuracy over seeds (%).

    A report, not a choice: the cell is the read-out chosen beforehand on held-out auxiliary classes.
    Where inter-modal transfer (Table 5.5) has no held-out data to choose on, it shows what hangs on it."""
    rows = []
    for s, r in results.items():
        t = thesis_tables.get(s.table)
        by_layer = r.readouts
        rows.append([s.table, s.row, s.column, t.cell(s.row, s.column) if t is not None else None,
                     *(round(percent(mean_std(by_layer[layer])[0]), 1) if layer in by_layer else None
                       for layer in layers), len(r.accuracies), r.source])
    return rows


DRAW_HEADER = ("table", "row", "column", "fixed rule", "fixed std", "fixed seeds", "draws mean", "draws std",
               "draws min", "draws max", "per draw", "draws", "source")


def draw_rows(fixed: Mapping[OneShotSpec, SpecResult], draws: Mapping[OneShotSpec, SpecResult]) -> list[list]:
    """The fixed class rule beside the random class draws, per spec (%); the fixed columns stay empty
    where ``fixed`` lacks the spec (its cell trained in another part of a split run)."""
    rows = []
    for s, d in draws.items():
        f = fixed.get(s)
        a = [percent(x) for x in d.accuracies]
        rows.append([s.table, s.row, s.column, None if f is None else round(percent(f.mean), 1),
                     None if f is None else round(percent(f.std), 1), None if f is None else len(f.accuracies),
                     round(percent(d.mean), 1), round(percent(d.std), 1), round(min(a), 1), round(max(a), 1),
                     " / ".join(f"{x:.1f}" for x in a), len(a), d.source])
    return rows


def auxiliary_curves(results: Mapping[OneShotSpec, SpecResult], table: str) -> dict[str, list[tuple[int, float, float]]]:
    """``column -> [(auxiliary classes, mean %, std %), ...]`` of a table's auxiliary-size rows."""
    out: dict[str, list] = {}
    for s, r in results.items():
        if s.table == table and s.n_auxiliary is not None:
            out.setdefault(s.column, []).append((int(s.n_auxiliary), percent(r.mean), percent(r.std)))
    return {k: sorted(v) for k, v in out.items()}


def auxiliary_figure(curves: Mapping[str, Sequence[tuple[int, float, float]]], title: str, *,
                     thesis: Mapping[str, Sequence[tuple[int, float]]] | None = None):
    """Figs. 5.8/5.12 analogue: one-shot accuracy over the auxiliary-set size, one line per
    column (modality or method), error bars = std over seeds; the thesis' values dashed."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4))
    for i, (name, pts) in enumerate(curves.items()):
        k, m, sd = (np.array(v, dtype=float) for v in zip(*pts))
        line = ax.errorbar(k, m, yerr=sd, marker="o", capsize=3, label=f"{name} (ours)")
        if thesis and name in thesis:
            tk, tv = zip(*sorted(thesis[name]))
            ax.plot(tk, tv, linestyle="--", color=line[0].get_color(), alpha=0.6, label=f"{name} (thesis)")
    ax.set_xlabel("auxiliary (training) classes")
    ax.set_ylabel("one-shot accuracy [%]")
    ax.set_ylim(0, 100)
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def thesis_curves(thesis_table, columns: Sequence[str]) -> dict[str, list[tuple[int, float]]]:
    """The printed values of an auxiliary-size table as ``column -> [(K, value)]``."""
    out = {}
    for c in columns:
        pts = []
        for row in thesis_table.row_names:
            k = int(str(row).split()[0])
            v = thesis_table.cell(row, c)
            if v is not None:
                pts.append((k, float(v)))
        out[c] = pts
    return out


#: UMAP figures (Figs. 5.9, 5.11, 5.14 analogues): (table, row, column) -> (figure name, caption).
UMAP_FIGURES = {
    ("5.7", "SL-DML (ours)", "Accuracy"): ("fig5_9a_ntu120_sl_dml_umap", "Fig. 5.9a analogue: NTU-120 evaluation "
                                          "classes, SL-DML (100 auxiliary classes)"),
    ("5.3", "23 train / 4 val", "Inertial"): ("fig5_9b_utd_mhad_imu_umap", "Fig. 5.9b analogue: UTD-MHAD inertial, "
                                              "23 auxiliary / 4 evaluation classes"),
    ("5.5", "Inertial -> Skeleton (Dense)", "Accuracy"): ("fig5_11a_inertial_to_skeleton_umap",
                                                          "Fig. 5.11a analogue: trained on inertial, evaluated on skeleton"),
    ("5.5", "Skeleton -> Inertial (Dense)", "Accuracy"): ("fig5_11b_skeleton_to_inertial_umap",
                                                          "Fig. 5.11b analogue: trained on skeleton, evaluated on inertial"),
    ("5.7", "Skeleton-DML (ours)", "Accuracy"): ("fig5_14_ntu120_skeleton_dml_umap",
                                                 "Fig. 5.14 analogue: NTU-120 evaluation classes, Skeleton-DML"),
}


def umap_figures(results: Mapping[OneShotSpec, SpecResult], class_names: Sequence[str], *, seed: int = 0,
                 wanted: Mapping[tuple, tuple[str, str]] = UMAP_FIGURES):
    """``(name, caption, figure)`` for every result in ``wanted`` that kept its embeddings: the
    evaluation samples of its first seed in 2-D (:func:`thesis_lib.figures.embedding.umap_figure`)."""
    from ..figures.embedding import umap_figure

    out = []
    for s, r in results.items():
        key = (s.table, s.row, s.column)
        if key in wanted and r.embeddings is not None and len(r.embeddings) >= 3:
            name, caption = wanted[key]
            title = f"{caption}\n({r.source} data, one-shot accuracy {percent(r.accuracies[0]):.1f} %)"
            fig = umap_figure(r.embeddings, r.embedding_labels, class_names, references=np.arange(r.n_references),
                              title=title, seed=seed)
            out.append((name, caption + f" ({r.source})", fig))
    return out


__all__ = ["METHODS", "RECIPES", "METHOD_REPRESENTATION", "OneShotSpec", "TABLE_SPECS", "TABLES", "TABLE_DATASET",
           "SIMITATE_ROWS", "SIMITATE_EVALUATION", "NTU_AUXILIARY_SIZES", "specs", "utd_arrays", "ntu_split",
           "ntu_protocol_rows", "cap_per_class", "utd_references", "simitate_split", "record_names", "regenerable", "split_for", "render_params",
           "modality_sample", "ImageBank", "RunSettings", "lite_trunk", "trunk_from", "describe", "spec_config", "SpecResult",
           "fit_spec", "run", "run_specs", "has_class_choice", "draw_split", "class_draws", "draw_specs", "search_spec", "Recipe", "SearchResult", "recipe_search", "SEARCH_HEADER",
           "fused_scaling_search", "SCALING_HEADER", "scaling_rows", "INERTIAL_SCALINGS",
           "inertial_scaling_search", "best_inertial_scaling", "image_size_search",
           "IMAGE_SIZE_HEADER", "image_size_rows", "best_image_size", "epochs_search", "best_epochs", "epochs_rule",
           "EPOCHS_HEADER", "epochs_rows",
           "search_rows", "best_recipe", "cells", "not_regenerated_rows", "VS_HEADER", "vs_thesis", "readout_header", "readout_layers", "readout_rows",
           "DRAW_HEADER", "draw_rows", "UMAP_FIGURES", "umap_figures", "auxiliary_curves", "auxiliary_figure", "thesis_curves"]
