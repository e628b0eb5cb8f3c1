"""UTD-MHAD one-shot protocols of thesis Tables 5.3-5.5, as pure functions of sample metadata.

Every protocol takes three parallel arrays over the same collection of samples, ``labels``
(zero-based action, ``a - 1``), ``subjects`` and ``trials`` (one-based, as in the file names
``aA_sS_tT``), and returns a :class:`OneShotSplit`: indices into that collection for training
(``auxiliary``), the one reference per evaluation class (``references``, in the order of
``evaluation_classes``) and every other evaluation sample (``queries``). A query is classified by
its nearest reference (:mod:`thesis_lib.metrics.one_shot`). :func:`utd_metadata` builds the arrays
from UTD-MHAD file or sample names.

Thesis Sec. 5.5.2: "We always used the first trial of the first subject as reference sample and
the remainder for testing" -> the reference of every evaluation class is ``s1_t1``
(:data:`REFERENCE`). UTD-MHAD has it for all 27 actions (the three missing cells are ``t4``).

* Table 5.3, auxiliary-set reduction (:func:`auxiliary_reduction`): 23/4, 19/8, 15/12, 11/16,
  7/20, 3/24 auxiliary/evaluation classes. The thesis does not list the classes. Rule used here
  (the same as :func:`thesis_lib.data.splits.utd_one_shot`): the auxiliary classes are the first K
  actions in the dataset's order (a1..aK), the evaluation classes the last 27 - K (a(K+1)..a27),
  so the evaluation set grows as auxiliary classes are "moved over" (Sec. 5.5.2).
  :func:`random_class_split` draws the auxiliary classes at random (seeded) for the spread over
  class choices.
* Table 5.4, inter-joint on inertial data (:func:`inter_joint`): the inertial sensor is worn on
  the **right** wrist for actions 1-21 and on the **right** thigh for actions 22-27 (the dataset's
  documentation, Chen et al. 2015; the thesis itself says "right wrist or ... right hip" in
  Sec. 4.4.1 and "wrist"/"leg" in Sec. 5.5.2). Table 5.4 labels the rows "Left wrist"/"Left leg";
  that contradicts the dataset and the thesis's own Chapter 4, so placements are named ``"wrist"``
  and ``"thigh"`` here. Training uses the classes of one placement, evaluation those of the other:
  21/6 (train wrist), 6/21 (train thigh), 6/6 (train on 6 of the 21 wrist classes) and 6/6 (train
  thigh, evaluate on 6 of the wrist classes). The thesis does not say which 6 wrist classes;
  default: the first 6 (a1..a6), or a seeded random draw.
* Table 5.5, inter-modal (:func:`inter_modal`): train on every action of one modality, evaluate
  on every action of the other, with one ``s1_t1`` reference per class in the evaluation modality.
  Classes are shared by design; the modalities are disjoint (``auxiliary_modality`` !=
  ``evaluation_modality``), so nothing of the evaluation modality is seen in training.

Model selection never touches evaluation classes: :func:`carve_validation_classes` holds out a
seeded subset of the *auxiliary* classes as a one-shot validation split.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Iterable, Sequence

import numpy as np

from . import utd_mhad

N_CLASSES = utd_mhad.N_ACTIONS  # 27
#: (subject, trial) of every one-shot reference (thesis Sec. 5.5.2).
REFERENCE = (1, 1)
#: Auxiliary-class counts K of Table 5.3 (evaluation classes: 27 - K).
AUXILIARY_SIZES = (23, 19, 15, 11, 7, 3)
#: Zero-based labels by sensor placement: actions 1-21 wrist, 22-27 thigh.
PLACEMENT_CLASSES = {"wrist": tuple(range(utd_mhad.LAST_WRIST_ACTION)),
                     "thigh": tuple(range(utd_mhad.LAST_WRIST_ACTION, N_CLASSES))}
#: Rows of Table 5.4: (#train classes, #evaluation classes, train placement).
INTER_JOINT_ROWS = ((21, 6, "wrist"), (6, 21, "thigh"), (6, 6, "wrist"), (6, 6, "thigh"))
#: Rows of Table 5.5: (train modality, evaluation modality).
INTER_MODAL_ROWS = (("skeleton", "inertial"), ("inertial", "skeleton"))
MODALITIES = ("skeleton", "inertial")


@dataclass(frozen=True, eq=False)
class OneShotSplit:
    """Indices into one sample collection; ``references[i]`` is the exemplar of ``evaluation_classes[i]``.

    ``auxiliary_modality`` / ``evaluation_modality`` name the modality whose images are used for
    training / for queries and references (equal except for the inter-modal protocol).
    """

    name: str
    auxiliary: np.ndarray
    queries: np.ndarray
    references: np.ndarray
    auxiliary_classes: tuple[int, ...]
    evaluation_classes: tuple[int, ...]
    auxiliary_modality: str | None = None
    evaluation_modality: str | None = None
    info: dict[str, Any] = field(default_factory=dict)

    @property
    def inter_modal(self) -> bool:
        return self.auxiliary_modality != self.evaluation_modality

    def sizes(self) -> dict[str, int]:
        return {"auxiliary": len(self.auxiliary), "queries": len(self.queries), "references": len(self.references),
                "auxiliary_classes": len(self.auxiliary_classes), "evaluation_classes": len(self.evaluation_classes)}

    def check(self, labels) -> None:
        """Raise ValueError unless the protocol's invariants hold for ``labels``.

        Exactly one reference per evaluation class, in order; queries only of evaluation classes
        and disjoint from the references; training only of auxiliary classes; and, unless the
        protocol is inter-modal, no evaluation class among the auxiliary classes.
        """
        y = np.asarray(labels)
        if list(y[self.references]) != list(self.evaluation_classes):
            raise ValueError(f"{self.name}: references do not match the evaluation classes one to one")
        if np.intersect1d(self.queries, self.references).size:
            raise ValueError(f"{self.name}: a reference is also a query")
        if not np.isin(y[self.queries], self.evaluation_classes).all():
            raise ValueError(f"{self.name}: a query is not of an evaluation class")
        if not np.isin(y[self.auxiliary], self.auxiliary_classes).all():
            raise ValueError(f"{self.name}: a training sample is not of an auxiliary class")
        if not self.inter_modal:
            if set(self.auxiliary_classes) & set(self.evaluation_classes):
                raise ValueError(f"{self.name}: evaluation classes are also auxiliary classes")
            if np.intersect1d(self.auxiliary, np.concatenate([self.queries, self.references])).size:
                raise ValueError(f"{self.name}: a training sample is also evaluated")


def utd_metadata(names: Iterable[str]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(labels, subjects, trials)`` from UTD-MHAD names (``a3_s2_t4[_skeleton][.mat]``)."""
    keys = [utd_mhad.parse_name(n)[0] for n in names]
    return (np.array([k.action - 1 for k in keys], dtype=np.int64), np.array([k.subject for k in keys], dtype=np.int64),
            np.array([k.trial for k in keys], dtype=np.int64))


def _arrays(labels, subjects, trials):
    y, s, t = (np.asarray(a, dtype=np.int64) for a in (labels, subjects, trials))
    if not (y.shape == s.shape == t.shape) or y.ndim != 1:
        raise ValueError(f"labels, subjects, trials must be 1-d and of equal length, got {y.shape}, {s.shape}, {t.shape}")
    return y, s, t


def _indices(mask: np.ndarray) -> np.ndarray:
    return np.flatnonzero(mask).astype(np.int64)


def references_for(labels, subjects, trials, classes: Sequence[int], reference: tuple[int, int] = REFERENCE) -> np.ndarray:
    """The index of the ``(subject, trial)`` sample of each class, in the order of ``classes``."""
    y, s, t = _arrays(labels, subjects, trials)
    out = []
    for c in classes:
        hit = np.flatnonzero((y == c) & (s == reference[0]) & (t == reference[1]))
        if len(hit) != 1:
            raise ValueError(f"expected one reference a{c + 1}_s{reference[0]}_t{reference[1]}, found {len(hit)}")
        out.append(int(hit[0]))
    return np.array(out, dtype=np.int64)


def class_split(labels, subjects, trials, auxiliary_classes: Sequence[int], evaluation_classes: Sequence[int], *,
                name: str, modality: str | None = None, evaluation_modality: str | None = None,
                reference: tuple[int, int] = REFERENCE, **info) -> OneShotSplit:
    """The general one-shot split: train on every sample of ``auxiliary_classes``; one
    ``reference`` sample per evaluation class; every other evaluation-class sample is a query."""
    y, s, t = _arrays(labels, subjects, trials)
    aux, ev = tuple(int(c) for c in auxiliary_classes), tuple(int(c) for c in evaluation_classes)
    if not ev:
        raise ValueError("no evaluation classes")
    if len(set(ev)) != len(ev) or len(set(aux)) != len(aux):
        raise ValueError("repeated classes")
    refs = references_for(y, s, t, ev, reference)
    is_query = np.isin(y, ev)
    is_query[refs] = False
    split = OneShotSplit(name, auxiliary=_indices(np.isin(y, aux)), queries=_indices(is_query), references=refs,
                         auxiliary_classes=aux, evaluation_classes=ev, auxiliary_modality=modality,
                         evaluation_modality=modality if evaluation_modality is None else evaluation_modality,
                         info={"reference": f"s{reference[0]}_t{reference[1]}", **info})
    split.check(y)
    return split


def auxiliary_reduction(labels, subjects, trials, n_auxiliary: int = 23, *, modality: str | None = None,
                        n_classes: int = N_CLASSES) -> OneShotSplit:
    """Table 5.3: auxiliary a1..aK (first K actions), evaluation a(K+1)..a27 (the last 27 - K)."""
    if not 1 <= n_auxiliary < n_classes:
        raise ValueError(f"n_auxiliary must be in 1..{n_classes - 1}, not {n_auxiliary}")
    return class_split(labels, subjects, trials, range(n_auxiliary), range(n_auxiliary, n_classes),
                       name=f"utd_mhad_one_shot_aux{n_auxiliary}_eval{n_classes - n_auxiliary}", modality=modality,
                       rule="first K actions auxiliary, last 27 - K evaluation")


def random_class_split(labels, subjects, trials, n_auxiliary: int, seed: int, *, modality: str | None = None,
                       n_classes: int = N_CLASSES) -> OneShotSplit:
    """Table 5.3 with K auxiliary classes drawn at random (``numpy.random.default_rng(seed)``)."""
    if not 1 <= n_auxiliary < n_classes:
        raise ValueError(f"n_auxiliary must be in 1..{n_classes - 1}, not {n_auxiliary}")
    aux = np.sort(np.random.default_rng(seed).choice(n_classes, size=n_auxiliary, replace=False))
    ev = np.setdiff1d(np.arange(n_classes), aux)
    return class_split(labels, subjects, trials, aux, ev, modality=modality, seed=seed, rule="random classes",
                       name=f"utd_mhad_one_shot_aux{n_auxiliary}_eval{n_classes - n_auxiliary}_seed{seed}")


def _subset(classes: tuple[int, ...], n: int | None, seed: int | None) -> tuple[int, ...]:
    if n is None or n == len(classes):
        return classes
    if not 1 <= n <= len(classes):
        raise ValueError(f"cannot take {n} of {len(classes)} classes")
    if seed is None:
        return classes[:n]
    return tuple(int(c) for c in np.sort(np.random.default_rng(seed).choice(classes, size=n, replace=False)))


def inter_joint(labels, subjects, trials, train_placement: str = "wrist", *, n_auxiliary: int | None = None,
                n_evaluation: int | None = None, seed: int | None = None) -> OneShotSplit:
    """Table 5.4 on inertial data: train on ``train_placement``'s classes, evaluate on the other's.

    ``n_auxiliary`` / ``n_evaluation`` take that many of a placement's classes (None: all of
    them): the first ones in action order, or a seeded draw where ``seed`` is given. The rows of
    Table 5.4 are :data:`INTER_JOINT_ROWS`, e.g. ``inter_joint(..., "wrist", n_auxiliary=6)``.
    """
    if train_placement not in PLACEMENT_CLASSES:
        raise ValueError(f"train_placement must be one of {tuple(PLACEMENT_CLASSES)}")
    other = "thigh" if train_placement == "wrist" else "wrist"
    aux = _subset(PLACEMENT_CLASSES[train_placement], n_auxiliary, seed)
    ev = _subset(PLACEMENT_CLASSES[other], n_evaluation, seed)
    name = f"utd_mhad_inter_joint_{train_placement}{len(aux)}_{other}{len(ev)}" + ("" if seed is None else f"_seed{seed}")
    return class_split(labels, subjects, trials, aux, ev, name=name, modality="inertial",
                       train_placement=train_placement, evaluation_placement=other, seed=seed)


def inter_joint_row(labels, subjects, trials, row: int, seed: int | None = None) -> OneShotSplit:
    """Row ``row`` (0-based) of Table 5.4 (:data:`INTER_JOINT_ROWS`)."""
    n_aux, n_eval, placement = INTER_JOINT_ROWS[row]
    return inter_joint(labels, subjects, trials, placement, n_auxiliary=n_aux, n_evaluation=n_eval, seed=seed)


def inter_modal(labels, subjects, trials, train_modality: str = "skeleton", evaluation_modality: str = "inertial",
                n_classes: int = N_CLASSES) -> OneShotSplit:
    """Table 5.5: every action of ``train_modality`` trains; every action of the other modality is
    evaluated (references ``s1_t1`` and queries in ``evaluation_modality``)."""
    if {train_modality, evaluation_modality} != set(MODALITIES):
        raise ValueError(f"train and evaluation modality must be {MODALITIES} in some order")
    every = tuple(range(n_classes))
    return class_split(labels, subjects, trials, every, every, modality=train_modality,
                       evaluation_modality=evaluation_modality,
                       name=f"utd_mhad_inter_modal_{train_modality}_to_{evaluation_modality}")


def table_5_3(labels, subjects, trials, modality: str | None = None) -> list[OneShotSplit]:
    """The six Table 5.3 splits (deterministic rule), in the table's row order."""
    return [auxiliary_reduction(labels, subjects, trials, k, modality=modality) for k in AUXILIARY_SIZES]


def carve_validation_classes(split: OneShotSplit, labels, subjects, trials, n_classes: int, seed: int, *,
                             reference: tuple[int, int] = REFERENCE,
                             always: Sequence[int] = ()) -> tuple[OneShotSplit, OneShotSplit]:
    """Hold out ``n_classes`` auxiliary classes (seeded) as a one-shot validation split.

    Returns ``(fit_split, validation_split)``: the first trains on the remaining auxiliary classes
    and keeps the evaluation part of ``split`` untouched; the second has the held-out auxiliary
    classes as its evaluation classes (references by the same ``reference`` rule, falling back to
    the lowest-index sample of a class that lacks it), for selecting a model without ever looking
    at evaluation classes. ``always``: auxiliary classes held out in every draw, the other
    ``n_classes - len(always)`` drawn from the rest (e.g. the thigh-IMU actions, so that the
    held-out classes mix both sensor placements as the evaluation sets do).
    """
    y, s, t = _arrays(labels, subjects, trials)
    aux = split.auxiliary_classes
    if not 1 <= n_classes < len(aux):
        raise ValueError(f"need 1 <= n_classes < {len(aux)} auxiliary classes, got {n_classes}")
    always = tuple(int(c) for c in always)
    if not set(always) <= set(aux) or len(always) > n_classes:
        raise ValueError(f"always-held-out classes {always} must be at most {n_classes} of the auxiliary classes {aux}")
    rest = [c for c in aux if c not in always]
    drawn = np.random.default_rng(seed).choice(rest, size=n_classes - len(always), replace=False)
    held = tuple(int(c) for c in np.sort(np.concatenate([np.asarray(always, dtype=np.int64), drawn])))
    keep = tuple(c for c in aux if c not in held)
    in_aux = np.zeros(len(y), dtype=bool)
    in_aux[split.auxiliary] = True
    refs = []
    for c in held:
        members = np.flatnonzero(in_aux & (y == c))
        exact = members[(s[members] == reference[0]) & (t[members] == reference[1])]
        refs.append(int(exact[0] if len(exact) else members[0]))
    refs = np.array(refs, dtype=np.int64)
    is_val = in_aux & np.isin(y, held)
    is_query = is_val.copy()
    is_query[refs] = False
    fit = OneShotSplit(f"{split.name}+fit", auxiliary=_indices(in_aux & np.isin(y, keep)), queries=split.queries,
                       references=split.references, auxiliary_classes=keep, evaluation_classes=split.evaluation_classes,
                       auxiliary_modality=split.auxiliary_modality, evaluation_modality=split.evaluation_modality,
                       info={**split.info, "validation_classes": held, "validation_seed": seed})
    val = OneShotSplit(f"{split.name}+val", auxiliary=fit.auxiliary, queries=_indices(is_query), references=refs,
                       auxiliary_classes=keep, evaluation_classes=held, auxiliary_modality=split.auxiliary_modality,
                       evaluation_modality=split.auxiliary_modality, info={"validation_seed": seed})
    return fit, val


__all__ = ["OneShotSplit", "utd_metadata", "references_for", "class_split", "auxiliary_reduction",
           "random_class_split", "inter_joint", "inter_joint_row", "inter_modal", "table_5_3",
           "carve_validation_classes", "REFERENCE", "AUXILIARY_SIZES", "PLACEMENT_CLASSES", "INTER_JOINT_ROWS",
           "INTER_MODAL_ROWS", "N_CLASSES"]
