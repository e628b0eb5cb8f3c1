"""Evaluation protocols: which samples train, which test, which are one-shot references.

A :class:`Split` holds sorted integer indices into the collection it was computed from: an
:class:`~thesis_lib.data.ntu_statistics.NTUStatistics` table, a list of
:class:`~thesis_lib.data.sample.Sample` (or of sample tuples, e.g. UTD-MHAD skeleton/inertial
pairs, judged by their first element), a list of sample names, or PKU-MMD label records.
Samples a protocol does not cover (e.g. NTU-120-only setups under an NTU-60 protocol) are in no
part. Everything is a pure function of the metadata, so splits are deterministic; the only
random choice, the validation carve-out, takes a seed.

Protocols (thesis Sec. 3.4.1-3.4.2, 5.5.2, 6.4.1):

- NTU RGB+D 60 cross-subject (the 20 official training subjects) and cross-view (cameras 2, 3
  train, camera 1 tests) [Shahroudy et al. 2016].
- NTU RGB+D 120 cross-subject (the 53 official training subjects) and cross-setup (even setup
  ids train, odd ones test) [Liu et al. 2020]. The thesis calls cross-view protocols cross-setup.
- NTU RGB+D 120 one-shot: 20 evaluation classes A1, A7, ..., A115, the other 100 auxiliary;
  exemplars ``S001C003P008R001Aaaa`` for a < 60 and ``S018C003P008R001Aaaa`` for a > 60 (the
  official README). The auxiliary-set reduction of Tables 5.1/5.8 trains on 100, 80, 60, 40, 20
  auxiliary classes against the same ("static") evaluation set. The thesis only says this
  follows Liu et al. [Liu+20a] and does not list the classes; here the reduced set is the first
  N auxiliary classes in ascending action id (a documented choice).
- UTD-MHAD cross-subject: subjects 1, 3, 5, 7 train, 2, 4, 6, 8 test [Chen et al. 2015].
- UTD-MHAD one-shot (thesis Sec. 5.5.2, Table 5.3): auxiliary classes a1..aK, evaluation classes
  a(K+1)..a27, K in 23, 19, 15, 11, 7, 3; the reference of each evaluation class is the first
  trial of the first subject (``s1_t1``), the rest of the evaluation classes is the test set.
- PKU-MMD cross-view / cross-subject from the official split files; the "validation" list there
  is the test set of the protocol.

Model selection never uses ``test``: use the final epoch, or :func:`carve_validation` /
:func:`holdout` (a validation part carved from the training part only).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any, Callable, Sequence

import numpy as np

from . import ntu, pku_mmd, utd_mhad
from .ntu_statistics import NTUStatistics

NTU60_TRAIN_SUBJECTS = (1, 2, 4, 5, 8, 9, 13, 14, 15, 16, 17, 18, 19, 25, 27, 28, 31, 34, 35, 38)
#: Liu et al. (2020), Sec. "Cross-Subject Evaluation": the 53 training subjects of NTU RGB+D 120.
NTU120_TRAIN_SUBJECTS = NTU60_TRAIN_SUBJECTS + (
    45, 46, 47, 49, 50, 52, 53, 54, 55, 56, 57, 58, 59, 70, 74, 78, 80, 81, 82, 83, 84, 85, 86, 89, 91,
    92, 93, 94, 95, 97, 98, 100, 103)
NTU60_TRAIN_CAMERAS = (2, 3)
NTU60_N_CLASSES, NTU120_N_CLASSES = 60, 120

#: One-based action ids of the NTU-120 one-shot evaluation classes: A1, A7, ..., A115.
NTU120_ONE_SHOT_ACTIONS = tuple(range(1, NTU120_N_CLASSES + 1, 6))
#: Auxiliary-set sizes of thesis Tables 5.1 and 5.8.
NTU120_AUXILIARY_SIZES = (100, 80, 60, 40, 20)

UTD_TRAIN_SUBJECTS = (1, 3, 5, 7)
#: Auxiliary-class counts K of thesis Table 5.3 (evaluation classes: the other 27 - K).
UTD_ONE_SHOT_AUXILIARY = (23, 19, 15, 11, 7, 3)
UTD_REFERENCE = (1, 1)  # (subject, trial) of every one-shot exemplar


@dataclass(frozen=True, eq=False)
class Split:
    """Indices into the source collection. ``references[i]`` is the exemplar of ``classes[i]``.

    ``classes`` / ``auxiliary_classes`` (zero-based labels) are set for one-shot protocols;
    ``info`` carries protocol details (e.g. the validation subjects).
    """

    name: str
    train: np.ndarray
    test: np.ndarray
    val: np.ndarray | None = None
    references: np.ndarray | None = None
    classes: tuple[int, ...] | None = None
    auxiliary_classes: tuple[int, ...] | None = None
    info: dict[str, Any] = field(default_factory=dict)

    def sizes(self) -> dict[str, int]:
        parts = {"train": self.train, "val": self.val, "test": self.test, "references": self.references}
        return {k: int(len(v)) for k, v in parts.items() if v is not None}

    def select(self, items: Sequence, part: str = "train") -> list:
        """The items of one part (``train``, ``val``, ``test``, ``references``) of ``items``."""
        idx = getattr(self, part)
        if idx is None:
            raise ValueError(f"split {self.name!r} has no {part!r} part")
        return [items[i] for i in idx]


# --------------------------------------------------------------------------- metadata columns

_COLUMNS = ("name", "label", "subject", "camera", "setup", "replication")


def _first(item):
    return item[0] if isinstance(item, tuple) else item


def columns(source, parse: Callable[[str], dict] | None = None) -> dict[str, np.ndarray]:
    """Metadata columns of a collection (int columns use -1 where a value is unknown)."""
    if isinstance(source, NTUStatistics):
        return {"name": source.name, "label": source.label, "subject": source.subject, "camera": source.camera,
                "setup": source.setup, "replication": source.replication}
    rows = []
    for item in source:
        item = _first(item)
        if isinstance(item, str):
            rows.append({"name": item, **(parse(item) if parse else {})})
        elif isinstance(item, pku_mmd.PKULabels):
            rows.append({"name": item.video})
        else:  # a Sample
            rows.append({"name": item.name, **{k: getattr(item, k) for k in _COLUMNS[1:]}})
    out = {"name": np.array([r["name"] for r in rows], dtype=str)}
    for key in _COLUMNS[1:]:
        out[key] = np.array([-1 if r.get(key) is None else r[key] for r in rows], dtype=np.int64)
    return out


def _ntu_parse(name: str) -> dict:
    n = ntu.parse_sample_name(name)
    return {"label": n.label, "subject": n.subject, "camera": n.camera, "setup": n.setup,
            "replication": n.replication}


def _utd_parse(name: str) -> dict:
    key, _ = utd_mhad.parse_name(name)
    return {"label": key.action - 1, "subject": key.subject, "replication": key.trial}


def _any_parse(name: str) -> dict:
    """NTU or UTD-MHAD metadata from a name; only the name for anything else (e.g. PKU-MMD videos)."""
    for parse in (_ntu_parse, _utd_parse):
        try:
            return parse(name)
        except ValueError:
            continue
    return {}


def _indices(mask: np.ndarray) -> np.ndarray:
    return np.flatnonzero(mask).astype(np.int64)


def _by_membership(name: str, values: np.ndarray, train_values, scope: np.ndarray, **info) -> Split:
    is_train = np.isin(values, train_values)
    return Split(name, train=_indices(scope & is_train), test=_indices(scope & ~is_train), info=info)


# --------------------------------------------------------------------------- NTU RGB+D

def _ntu_scope(cols: dict, dataset: str) -> np.ndarray:
    """NTU-60 protocols cover S001-S017 and A1-A60 only; NTU-120 ones every sample."""
    if dataset == "ntu60":
        return (cols["setup"] <= ntu.NTU60_MAX_SETUP) & (cols["label"] < NTU60_N_CLASSES)
    return np.ones(len(cols["name"]), dtype=bool)


def ntu60_cross_subject(source) -> Split:
    cols = columns(source, _ntu_parse)
    return _by_membership("ntu60_cross_subject", cols["subject"], NTU60_TRAIN_SUBJECTS, _ntu_scope(cols, "ntu60"))


def ntu60_cross_view(source) -> Split:
    cols = columns(source, _ntu_parse)
    return _by_membership("ntu60_cross_view", cols["camera"], NTU60_TRAIN_CAMERAS, _ntu_scope(cols, "ntu60"))


def ntu120_cross_subject(source) -> Split:
    cols = columns(source, _ntu_parse)
    return _by_membership("ntu120_cross_subject", cols["subject"], NTU120_TRAIN_SUBJECTS, _ntu_scope(cols, "ntu120"))


def ntu120_cross_setup(source) -> Split:
    cols = columns(source, _ntu_parse)
    even = cols["setup"][cols["setup"] % 2 == 0]
    return _by_membership("ntu120_cross_setup", cols["setup"], np.unique(even), _ntu_scope(cols, "ntu120"))


NTU_PROTOCOLS = {
    "ntu60_cross_subject": ntu60_cross_subject,
    "ntu60_cross_view": ntu60_cross_view,
    "ntu120_cross_subject": ntu120_cross_subject,
    "ntu120_cross_setup": ntu120_cross_setup,
}


def ntu_split(source, protocol: str) -> Split:
    """One of :data:`NTU_PROTOCOLS` by name."""
    if protocol not in NTU_PROTOCOLS:
        raise ValueError(f"unknown NTU protocol {protocol!r}; expected one of {sorted(NTU_PROTOCOLS)}")
    return NTU_PROTOCOLS[protocol](source)


def ntu120_one_shot_reference(action: int) -> str:
    """The official exemplar name of evaluation action ``A<action>`` (one-based)."""
    if action not in NTU120_ONE_SHOT_ACTIONS:
        raise ValueError(f"A{action} is not an NTU-120 one-shot evaluation class")
    setup = 1 if action < 60 else 18
    return f"S{setup:03d}C003P008R001A{action:03d}"


def ntu120_one_shot(source, n_auxiliary: int = 100) -> Split:
    """The NTU-120 one-shot protocol, optionally with a reduced auxiliary set (Tables 5.1, 5.8).

    ``train``: all samples of the first ``n_auxiliary`` auxiliary classes (ascending action id);
    ``references``: the 20 exemplars, in the order of ``classes``; ``test``: every other sample
    of the 20 evaluation classes (the same for every ``n_auxiliary``).
    """
    cols = columns(source, _ntu_parse)
    eval_classes = tuple(a - 1 for a in NTU120_ONE_SHOT_ACTIONS)
    auxiliary = tuple(c for c in range(NTU120_N_CLASSES) if c not in eval_classes)
    if not 1 <= n_auxiliary <= len(auxiliary):
        raise ValueError(f"n_auxiliary must be in 1..{len(auxiliary)}, not {n_auxiliary}")
    used = auxiliary[:n_auxiliary]
    position = {n: i for i, n in enumerate(cols["name"])}
    ref_names = [ntu120_one_shot_reference(a) for a in NTU120_ONE_SHOT_ACTIONS]
    absent = [n for n in ref_names if n not in position]
    if absent:
        raise ValueError(f"the one-shot exemplars {absent} are not in the source collection")
    references = np.array([position[n] for n in ref_names], dtype=np.int64)
    is_eval = np.isin(cols["label"], eval_classes)
    is_eval[references] = False
    return Split(f"ntu120_one_shot_aux{n_auxiliary}", train=_indices(np.isin(cols["label"], used)),
                 test=_indices(is_eval), references=references, classes=eval_classes, auxiliary_classes=used)


# --------------------------------------------------------------------------- validation carve-out

def holdout(train_idx, labels, *, fraction: float, seed: int, by: str = "stratified",
                     groups=None) -> tuple[np.ndarray, np.ndarray]:
    """Split ``train_idx`` into (fit indices, validation indices); both sorted, disjoint, covering it.

    ``by="group"`` holds out whole training groups (subjects or setups), so validation mimics a
    cross-subject/cross-setup test; ``by="stratified"`` a per-class fraction of the training
    samples, for datasets without subject ids (ARIL, Simitate 80/20, Kinetics).

    ``labels`` and ``groups`` are indexed by the dataset index (full length). At least one
    group (or one sample per class with ``by="stratified"`` where a class has >= 2) is held out.
    """
    train_idx = np.asarray(train_idx, dtype=np.int64)
    if not 0.0 < fraction < 1.0:
        raise ValueError("fraction must be in (0, 1)")
    rng = np.random.default_rng(seed)
    if by == "group":
        if groups is None:
            raise ValueError("by='group' needs groups (subject or setup ids)")
        g = np.asarray(groups)[train_idx]
        uniq = np.unique(g)
        if len(uniq) < 2:
            raise ValueError("need at least two training groups to hold one out")
        n_val = min(len(uniq) - 1, max(1, int(round(fraction * len(uniq)))))
        held = rng.choice(uniq, size=n_val, replace=False)
        is_val = np.isin(g, held)
    elif by == "stratified":
        y = np.asarray(labels)[train_idx]
        is_val = np.zeros(len(train_idx), dtype=bool)
        for c in np.unique(y):
            members = np.flatnonzero(y == c)
            if len(members) < 2:
                continue  # a singleton class stays in training
            k = min(len(members) - 1, max(1, int(round(fraction * len(members)))))
            is_val[rng.choice(members, size=k, replace=False)] = True
    else:
        raise ValueError("by must be 'group' or 'stratified'")
    return np.sort(train_idx[~is_val]), np.sort(train_idx[is_val])


def carve_validation(split: Split, source, fraction: float = 0.1, seed: int = 0, by: str = "subject") -> Split:
    """Move all training samples of a seeded random subset of training groups to ``val``.

    The groups are the distinct values of column ``by`` (default: subject) among the training
    samples, so validation subjects are unseen in training, like the test subjects; ``round(
    fraction * n_groups)`` groups (at least one) are drawn with ``numpy.random.default_rng(seed)``
    from the sorted group list (:func:`holdout`). The test part is untouched.
    """
    groups = columns(source, _any_parse)[by]
    fit, val = holdout(split.train, None, fraction=fraction, seed=seed, by="group", groups=groups)
    chosen = np.unique(groups[val])
    return replace(split, name=f"{split.name}+val", train=fit, val=val,
                   info={**split.info, f"val_{by}s": tuple(int(g) for g in chosen), "val_seed": seed})


# --------------------------------------------------------------------------- UTD-MHAD

def utd_cross_subject(source) -> Split:
    """Odd subjects train, even subjects test."""
    cols = columns(source, _utd_parse)
    return _by_membership("utd_mhad_cross_subject", cols["subject"], UTD_TRAIN_SUBJECTS,
                          np.ones(len(cols["name"]), dtype=bool))


def utd_one_shot(source, n_auxiliary: int = 23) -> Split:
    """Auxiliary a1..aK train; references s1_t1 of a(K+1)..a27; the rest of those classes test."""
    n_classes = utd_mhad.N_ACTIONS
    if not 1 <= n_auxiliary < n_classes:
        raise ValueError(f"n_auxiliary must be in 1..{n_classes - 1}, not {n_auxiliary}")
    cols = columns(source, _utd_parse)
    eval_classes = tuple(range(n_auxiliary, n_classes))
    subject, trial = UTD_REFERENCE
    references = []
    for c in eval_classes:
        hit = np.flatnonzero((cols["label"] == c) & (cols["subject"] == subject) & (cols["replication"] == trial))
        if len(hit) != 1:
            raise ValueError(f"expected one reference a{c + 1}_s{subject}_t{trial}, found {len(hit)}")
        references.append(int(hit[0]))
    references = np.array(references, dtype=np.int64)
    is_eval = np.isin(cols["label"], eval_classes)
    is_eval[references] = False
    return Split(f"utd_mhad_one_shot_aux{n_auxiliary}", train=_indices(cols["label"] < n_auxiliary),
                 test=_indices(is_eval), references=references, classes=eval_classes,
                 auxiliary_classes=tuple(range(n_auxiliary)))


# --------------------------------------------------------------------------- PKU-MMD

def pku_mmd_split(source, protocol: str = "cross_view", root=None) -> Split:
    """PKU-MMD ``cross_view`` or ``cross_subject`` from the official split file (videos ``XXXX-V``)."""
    names = columns(source)["name"]
    train_names, test_names = pku_mmd.read_split_file(pku_mmd.split_file(protocol, root))
    is_train, is_test = np.isin(names, train_names), np.isin(names, test_names)
    return Split(f"pku_mmd_{protocol}", train=_indices(is_train), test=_indices(is_test),
                 info={"not_in_split_file": int((~is_train & ~is_test).sum())})
