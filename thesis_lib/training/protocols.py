"""The datasets and protocols of Tables 3.3-3.10, from real files where present, else synthetic.

Each function returns a :class:`Bundle`: the samples one table trains and tests on, their labels,
train/test indices of the dataset's protocol, the groups (subjects) a validation split may be
carved from, class names, and ``source`` = ``"real"`` or ``"synthetic"``. Where the real dataset
is not under the data root, the stand-in is a :func:`thesis_lib.data.synthetic.preset` of the
same shape (classes, joints, persons, subjects) with the real protocol applied to its metadata.

Real layouts looked for under the data root (one folder per dataset):

==================  ==========================================================================
table / dataset     files
==================  ==========================================================================
3.4 UTD-MHAD        ``utd_mhad/{Skeleton,Inertial}/*.mat`` (cross-subject: odd subjects train)
3.3 NTU RGB+D 120   ``ntu_rgbd/ntu120_3danno.pkl`` (PYSKL; ``xsub_*`` / ``xset_*`` splits)
3.5 ARIL            ``aril/{train,test}_data_split_amp.mat`` (the authors' 1,116 / 278 split)
3.6 Simitate        ``simitate/<category>/<class>/<person>/*.csv`` (80/20 per class)
3.7 ETRI-Activity3D ``etri_activity3d/*.csv`` (cross-subject: ids divisible by 3 test)
3.8 Toyota          ``toyota_smarthome/*_pose3d.json`` (cross-subject, mpcA)
3.9 UAV-Human       ``uav_human/*.txt`` (CSv1)
3.10 Kinetics-400   ``kinetics_skeleton/kinetics_{train,val}/`` (ST-GCN json; val = test)
==================  ==========================================================================

``per_class`` caps the samples per class in train and in test (first ones in index order), so
the CPU profiles can run every table; ``None`` keeps the full protocol.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Sequence

import numpy as np

from ..config import dataset_dir
from ..data.sample import Sample


@dataclass
class Bundle:
    dataset: str
    samples: list  # Samples (UTD-MHAD: (skeleton, inertial) pairs), indexed by train/test
    labels: np.ndarray
    train: np.ndarray
    test: np.ndarray
    groups: np.ndarray | None  # subject ids for a validation carve-out (None: stratified)
    class_names: list[str]
    source: str  # "real" | "synthetic"
    protocol: str
    info: dict = field(default_factory=dict)

    @property
    def num_classes(self) -> int:
        return len(self.class_names)

    def sizes(self) -> dict:
        return {"train": int(len(self.train)), "test": int(len(self.test)), "classes": self.num_classes}


def cap_per_class(idx: np.ndarray, labels: np.ndarray, per_class: int | None) -> np.ndarray:
    """The first ``per_class`` indices of every class (all of them for ``None``), sorted."""
    idx = np.asarray(idx, dtype=np.int64)
    if per_class is None:
        return idx
    keep = [idx[labels[idx] == c][:per_class] for c in np.unique(labels[idx])]
    return np.sort(np.concatenate(keep)) if keep else idx


def _bundle(dataset, get, labels, train, test, groups, class_names, source, protocol, per_class, **info) -> Bundle:
    """Restrict to the capped train+test indices and generate/read only those samples."""
    labels = np.asarray(labels, dtype=np.int64)
    train, test = cap_per_class(train, labels, per_class), cap_per_class(test, labels, per_class)
    used = np.concatenate([train, test])
    samples = [get(int(i)) for i in used]
    g = None if groups is None else np.asarray(groups)[used]
    return Bundle(dataset, samples, labels[used], np.arange(len(train)), np.arange(len(train), len(used)), g,
                  list(class_names), source, protocol, info)


def _synthetic(name: str, scale: float, seed: int, **overrides):
    from ..data.synthetic import preset

    return preset(name, scale=scale, seed=seed, **overrides)


def _skeleton_stand_in(dataset: str, n_classes: int, n_subjects: int, scale: float, seed: int, n_persons: int = 2):
    """An NTU-shaped synthetic skeleton set with the dataset's class and subject counts."""
    return _synthetic("ntu120", scale, seed, n_classes=n_classes, n_subjects=n_subjects, n_persons=n_persons)


# -- UTD-MHAD (Table 3.4) ----------------------------------------------------------------------

def utd_mhad(data_root=None, *, per_class: int | None = None, scale: float = 1.0, seed: int = 0) -> Bundle:
    from ..data import splits, utd_mhad as utd

    folder = dataset_dir("utd_mhad", data_root)
    protocol = "cross-subject: subjects 1, 3, 5, 7 train, 2, 4, 6, 8 test"
    if folder is not None:
        pairs = utd.load_utd_mhad(folder).samples
        split = splits.utd_cross_subject(pairs)
        labels = [p[0].label for p in pairs]
        return _bundle("utd_mhad", lambda i: pairs[i], labels, split.train, split.test, [p[0].subject for p in pairs],
                       utd.ACTION_NAMES, "real", protocol, per_class)
    ds = _synthetic("utd_mhad", scale, seed)
    m = ds.meta
    train = np.flatnonzero(np.isin(m["subject"], splits.UTD_TRAIN_SUBJECTS))
    test = np.flatnonzero(~np.isin(m["subject"], splits.UTD_TRAIN_SUBJECTS))
    return _bundle("utd_mhad", lambda i: (ds[i]["skeleton"], ds[i]["inertial"]), m["label"], train, test, m["subject"],
                   ds.class_names if hasattr(ds, "class_names") else [str(c) for c in range(27)], "synthetic", protocol,
                   per_class)


# -- NTU RGB+D 120 (Table 3.3) -------------------------------------------------------------------

def ntu120(protocol: str = "CS", data_root=None, *, per_class: int | None = None, scale: float = 0.01,
           seed: int = 0) -> Bundle:
    """CS: the 53 official training subjects; CV (the thesis' name for cross-setup): even setups train."""
    from ..data import splits

    if protocol not in ("CS", "CV"):
        raise ValueError("protocol must be 'CS' or 'CV'")
    text = "cross-subject (53 training subjects)" if protocol == "CS" else "cross-setup (even setup ids train)"
    folder = dataset_dir("ntu_rgbd", data_root)
    pkl = folder / "ntu120_3danno.pkl" if folder is not None else None
    if pkl is not None and pkl.exists():
        from ..data import ntu, pyskl

        names = ("xsub_train", "xsub_val") if protocol == "CS" else ("xset_train", "xset_val")
        samples, train, test, _ = pyskl.load_pyskl(pkl, names, dataset="ntu120")
        subjects = [ntu.parse_sample_name(s.name).subject for s in samples]
        return _bundle("ntu120", lambda i: samples[i], [s.label for s in samples], train, test, subjects,
                       [ntu.action_name(a) for a in range(1, 121)], "real", text, per_class)
    ds = _synthetic("ntu120", scale, seed)
    m = ds.meta
    is_train = np.isin(m["subject"], splits.NTU120_TRAIN_SUBJECTS) if protocol == "CS" else m["setup"] % 2 == 0
    return _bundle("ntu120", ds.__getitem__, m["label"], np.flatnonzero(is_train), np.flatnonzero(~is_train),
                   m["subject"], ds.class_names, "synthetic", text, per_class)


# -- ARIL (Table 3.5) ----------------------------------------------------------------------------

def aril(data_root=None, *, per_class: int | None = None, scale: float = 1.0, seed: int = 0) -> Bundle:
    from ..data import aril as aril_reader

    folder = dataset_dir("aril", data_root)
    text = "the authors' train/test files (1,116 / 278)"
    if folder is not None and (folder / aril_reader.FILES["train"]).exists():
        samples, train, test = aril_reader.load_aril(folder)
        return _bundle("aril", lambda i: samples[i], [s.label for s in samples], train, test, None,
                       aril_reader.GESTURES, "real", text, per_class)
    ds = _synthetic("aril", scale, seed)
    m = ds.meta
    return _bundle("aril", ds.__getitem__, m["label"], np.flatnonzero(m["split"] == "train"),
                   np.flatnonzero(m["split"] == "test"), None, ds.class_names, "synthetic", "80/20 stand-in", per_class)


# -- Simitate (Table 3.6) ------------------------------------------------------------------------

def simitate(data_root=None, *, per_class: int | None = None, scale: float = 1.0, seed: int = 0) -> Bundle:
    from ..data import simitate_mocap

    folder = dataset_dir("simitate", data_root)
    text = "80/20 per class"
    if folder is not None and any(p.is_dir() for p in folder.glob("*/*/*")):
        samples, classes, _ = simitate_mocap.load_simitate_mocap(folder, on_error="skip")
        if samples:
            train, test = simitate_mocap.split_80_20([s.label for s in samples], [s.source for s in samples])
            return _bundle("simitate", lambda i: samples[i], [s.label for s in samples], train, test,
                           [s.subject or 0 for s in samples], classes, "real", text, per_class)
    ds = _synthetic("simitate", scale, seed)
    m = ds.meta
    return _bundle("simitate", ds.__getitem__, m["label"], np.flatnonzero(m["split"] == "train"),
                   np.flatnonzero(m["split"] == "test"), None, ds.class_names, "synthetic", text, per_class)


# -- ETRI, Toyota, UAV-Human, Kinetics (Tables 3.7-3.10) -----------------------------------------

def _folder_bundle(dataset, folder, load, is_train, class_names, text, per_class, groups_attr="subject") -> Bundle:
    samples = [s for s in load(folder, on_error="skip").samples if s.label is not None]
    train = np.array([i for i, s in enumerate(samples) if is_train(s)], dtype=np.int64)
    test = np.array([i for i, s in enumerate(samples) if not is_train(s)], dtype=np.int64)
    return _bundle(dataset, lambda i: samples[i], [s.label for s in samples], train, test,
                   [getattr(s, groups_attr) or 0 for s in samples], class_names, "real", text, per_class)


def _stand_in(dataset, n_classes, n_subjects, is_train_subject, text, per_class, scale, seed, n_persons=2) -> Bundle:
    ds = _skeleton_stand_in(dataset, n_classes, n_subjects, scale, seed, n_persons)
    m = ds.meta
    is_train = np.array([is_train_subject(int(s)) for s in m["subject"]])
    if is_train.all() or not is_train.any():  # a tiny stand-in may cover too few subjects: 80/20 instead
        is_train = np.arange(len(ds)) % 5 != 4
        text += " (stand-in too small for the subject split: every fifth sample tests)"
    return _bundle(dataset, ds.__getitem__, m["label"], np.flatnonzero(is_train), np.flatnonzero(~is_train),
                   m["subject"], [f"{dataset} {c}" for c in ds.class_names], "synthetic", text, per_class)


def etri(data_root=None, *, per_class: int | None = None, scale: float = 0.01, seed: int = 0) -> Bundle:
    from ..data import etri as reader

    text = "cross-subject: performers 3, 6, ..., 99 test"
    folder = dataset_dir("etri_activity3d", data_root)
    if folder is not None:
        return _folder_bundle("etri_activity3d", folder, reader.load_etri,
                              lambda s: not reader.is_cross_subject_test(s.subject),
                              [f"A{a:03d}" for a in range(1, reader.N_CLASSES + 1)], text, per_class)
    return _stand_in("etri_activity3d", reader.N_CLASSES, 100, lambda s: not reader.is_cross_subject_test(s), text,
                     per_class, scale, seed)


def toyota_smarthome(data_root=None, *, per_class: int | None = None, scale: float = 0.05, seed: int = 0) -> Bundle:
    from ..data import toyota_smarthome as reader

    text = "cross-subject (11 training subjects), mpcA"
    folder = dataset_dir("toyota_smarthome", data_root)
    if folder is not None:
        return _folder_bundle("toyota_smarthome", folder, reader.load_toyota_smarthome,
                              lambda s: reader.is_cross_subject_train(s.subject), reader.ACTIVITIES, text, per_class)
    return _stand_in("toyota_smarthome", len(reader.ACTIVITIES), 18, reader.is_cross_subject_train, text, per_class,
                     scale, seed, n_persons=1)


def uav_human(data_root=None, *, per_class: int | None = None, scale: float = 0.01, seed: int = 0) -> Bundle:
    from ..data import uav_human as reader

    text = "CSv1 (89 training subjects)"
    folder = dataset_dir("uav_human", data_root)
    if folder is not None:
        return _folder_bundle("uav_human", folder, reader.load_uav_human, lambda s: reader.is_csv1_train(s.subject),
                              [f"A{a:03d}" for a in range(reader.N_CLASSES)], text, per_class)
    return _stand_in("uav_human", reader.N_CLASSES, 119, reader.is_csv1_train, text, per_class, scale, seed)


def kinetics400(data_root=None, *, per_class: int | None = None, scale: float = 0.003, seed: int = 0) -> Bundle:
    from ..data import kinetics_skeleton as reader

    text = "ST-GCN pose features: kinetics_train / kinetics_val"
    folder = dataset_dir("kinetics_skeleton", data_root)
    if folder is not None:
        train_s = reader.load_kinetics_skeleton(folder, "train", on_error="skip").samples
        test_s = reader.load_kinetics_skeleton(folder, "val", on_error="skip").samples
        samples = train_s + test_s
        names = {s.label: s.label_name for s in samples}
        return _bundle("kinetics400", lambda i: samples[i], [s.label for s in samples], np.arange(len(train_s)),
                       np.arange(len(train_s), len(samples)), None, [names.get(c, str(c)) for c in range(400)], "real",
                       text, per_class)
    ds = _skeleton_stand_in("kinetics400", 400, 1, scale, seed)
    m = ds.meta
    is_train = m["replication"] % 5 != 0 if len(np.unique(m["replication"])) > 1 else np.arange(len(ds)) % 5 != 4
    return _bundle("kinetics400", ds.__getitem__, m["label"], np.flatnonzero(is_train), np.flatnonzero(~is_train), None,
                   [f"kinetics400 {c}" for c in ds.class_names], "synthetic",
                   text + " (stand-in: NTU-25 joints, 3-D, instead of OpenPose-18 2-D)", per_class)


def first_person(sample: Sample) -> Sample:
    """The sample with only its first person (UAV-Human "1 person" rows)."""
    return sample.with_data(sample.data[:1]) if sample.axes[0] == "person" else sample


BUNDLES = {"3.3": ntu120, "3.4": utd_mhad, "3.5": aril, "3.6": simitate, "3.7": etri, "3.8": toyota_smarthome,
           "3.9": uav_human, "3.10": kinetics400}

__all__ = ["Bundle", "cap_per_class", "utd_mhad", "ntu120", "aril", "simitate", "etri", "toyota_smarthome",
           "uav_human", "kinetics400", "first_person", "BUNDLES"]
