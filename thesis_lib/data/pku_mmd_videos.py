"""PKU-MMD untrimmed videos for action segmentation (thesis Ch. 6): records, the subset protocol, a cache.

A :class:`Video` is one skeleton file with its label file (all action instances of the video).
:func:`subset_protocol` applies an official split (``cross_view``: train L+R, test M, the
protocol of Ch. 6; or ``cross_subject``) to the videos whose skeleton file is present under the
data root: the sizes are computed from the files, never typed, and the protocol says whether it
is the full one or the available subset (:attr:`VideoProtocol.title`). With the whole release
under the data root the same code gives the full protocol unchanged.

Parsing the skeleton text (~0.1 s per file, 212 files) is paid once: :func:`load_skeletons`
keeps each video's array as an ``.npz`` in a cache folder, written atomically (temporary file +
rename), keyed by the source file's name, size and modification time.
"""

from __future__ import annotations

import os
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Mapping, Sequence

import numpy as np

from ..config import dataset_dir
from .pku_mmd import (N_CLASSES, RATE_HZ, VIEWS, PKULabels, load_labels, parse_video_name, read_skeleton,
                      read_split_file, split_file)
from .sample import SKELETON_AXES, Sample

SKELETON_DIR, LABEL_DIR = "PKU_Skeleton_Renew", "Train_Label_PKU_final"
PROTOCOL_TITLES = {"cross_view": "PKU-MMD cross-view", "cross_subject": "PKU-MMD cross-subject"}
SUBSET_SUFFIX = " (available subset)"


@dataclass(frozen=True)
class Video:
    """One untrimmed skeleton sequence and its action instances."""

    name: str  # "0036-L"
    skeleton: Path
    labels: PKULabels


def skeleton_files(root: str | Path) -> dict[str, Path]:
    """Video name -> skeleton file (``.txt`` or ``.txt.xz``) in ``<pku_mmd>/PKU_Skeleton_Renew``."""
    out = {}
    for p in sorted(Path(root, SKELETON_DIR).glob("*.txt*")):
        if p.name.endswith((".txt", ".txt.xz")):
            try:
                parse_video_name(p.name)
            except ValueError:
                continue
            out.setdefault(p.name.split(".", 1)[0], p)
    return out


@dataclass(frozen=True)
class VideoProtocol:
    """An official split restricted to the videos present; sizes computed from the files."""

    protocol: str
    train: tuple[Video, ...]
    test: tuple[Video, ...]
    official_train: int  # videos the split file lists
    official_test: int
    complete: bool  # every listed video is present: the full protocol

    @property
    def title(self) -> str:
        return PROTOCOL_TITLES[self.protocol] + ("" if self.complete else SUBSET_SUFFIX)

    def classes_present(self, part: str = "all") -> tuple[int, ...]:
        """Zero-based labels with at least one instance in ``part`` ("train", "test", "all")."""
        videos = {"train": self.train, "test": self.test, "all": self.train + self.test}[part]
        return tuple(sorted({int(x) for v in videos for x in v.labels.label}))

    def sizes(self) -> dict:
        n = lambda vs: int(sum(len(v.labels) for v in vs))  # noqa: E731
        return {"protocol": self.title, "train_videos": len(self.train), "train_listed": self.official_train,
                "train_instances": n(self.train), "test_videos": len(self.test), "test_listed": self.official_test,
                "test_instances": n(self.test), "classes_present": len(self.classes_present()),
                "classes_in_test": len(self.classes_present("test")), "classes": N_CLASSES}

    def restrict(self, n_train: int | None, n_test: int | None) -> "VideoProtocol":
        """The first ``n`` videos of each part (a profile's budget); marked as not complete."""
        tr = self.train if n_train is None else self.train[:n_train]
        te = self.test if n_test is None else self.test[:n_test]
        return VideoProtocol(self.protocol, tr, te, self.official_train, self.official_test,
                             self.complete and tr == self.train and te == self.test)


def subset_protocol(protocol: str = "cross_view", root: str | Path | None = None) -> VideoProtocol:
    """``protocol`` of ``<data root>/pku_mmd`` over the videos with a skeleton file (see module doc)."""
    base = dataset_dir("pku_mmd", root)
    if base is None:
        raise FileNotFoundError("pku_mmd/ not found under the data root (set THESIS_DATA_ROOT)")
    train_names, test_names = read_split_file(split_file(protocol, root))
    files = skeleton_files(base)
    labels = {x.video: x for x in load_labels(base / LABEL_DIR)}

    def videos(names: Iterable[str]) -> tuple[Video, ...]:
        return tuple(Video(n, files[n], labels[n]) for n in names if n in files and n in labels)

    train, test = videos(train_names), videos(test_names)
    complete = len(train) == len(train_names) and len(test) == len(test_names)
    return VideoProtocol(protocol, train, test, len(train_names), len(test_names), complete)


def validation_split(videos: Sequence[Video], fraction: float, seed: int) -> tuple[tuple[Video, ...], tuple[Video, ...]]:
    """(fit, validation) videos carved from training videos by *recording* (all views of one
    video number go to the same side, so validation never sees another view of a fit video)."""
    ids = sorted({parse_video_name(v.name)[0] for v in videos})
    rng = np.random.default_rng(seed)
    n_val = max(1, int(round(fraction * len(ids))))
    held = set(rng.choice(ids, size=min(n_val, len(ids) - 1), replace=False).tolist()) if len(ids) > 1 else set()
    fit = tuple(v for v in videos if parse_video_name(v.name)[0] not in held)
    val = tuple(v for v in videos if parse_video_name(v.name)[0] in held)
    return fit, val


# --------------------------------------------------------------------------- who moves in an instance

def _motion(x: np.ndarray, present: np.ndarray) -> float:
    """Summed frame-to-frame joint displacement of one person (``T x V x 3``), over pairs of frames
    where the person is present in both (a skeleton appearing from zeros is not motion)."""
    both = present[1:] & present[:-1]
    if not both.any():
        return 0.0
    step = np.linalg.norm(np.diff(x, axis=0), axis=-1).sum(axis=-1)  # T-1
    return float(step[both].sum())


def instance_persons(video: Video, sample: Sample, min_present: float = 0.5) -> list[dict]:
    """Per action instance of ``video``: its label, whether a second skeleton is present in at least
    ``min_present`` of its frames, and whether that second skeleton moves more than the first.

    The single-skeleton images of Tables 6.1-6.3 and 6.5 draw the first skeleton only
    (:func:`thesis_lib.representations.segmentation.render`), so an instance whose second
    skeleton moves more shows the less active person."""
    x = np.asarray(sample.data)  # M T V 3
    present = np.any(x != 0, axis=(2, 3))  # M T
    t = x.shape[1]
    out = []
    for lab, s, e in zip(video.labels.label, video.labels.start, video.labels.end):
        a, b = max(int(s), 0), min(int(e) + 1, t)  # inclusive end frame
        second = x.shape[0] > 1 and b > a and present[1, a:b].mean() >= min_present
        moves_more = bool(second and _motion(x[1, a:b], present[1, a:b]) > _motion(x[0, a:b], present[0, a:b]))
        out.append({"label": int(lab), "second_present": bool(second), "second_moves_more": moves_more})
    return out


PERSON_HEADER = ("part", "label", "class", "instances", "second skeleton present", "second moves more")


def person_statistics(protocol: VideoProtocol, samples: Mapping[str, Sample], class_names: Sequence[str] = (),
                      min_present: float = 0.5) -> list[list]:
    """Rows of :data:`PERSON_HEADER`: per part (train, test) and class present, the instances, those
    with a second skeleton in at least ``min_present`` of their frames, and those among them whose
    second skeleton moves more (:func:`instance_persons`), then one ``all classes`` row per part.
    Labels are one-based, as in the label files."""
    rows = []
    for part, videos in (("train", protocol.train), ("test", protocol.test)):
        per = [r for v in videos for r in instance_persons(v, samples[v.name], min_present)]
        labels = np.array([r["label"] for r in per], dtype=int)
        second = np.array([r["second_present"] for r in per], dtype=bool)
        more = np.array([r["second_moves_more"] for r in per], dtype=bool)
        for lab in np.unique(labels):
            m = labels == lab
            name = class_names[lab] if lab < len(class_names) else ""
            rows.append([part, int(lab) + 1, name, int(m.sum()), int(second[m].sum()), int(more[m].sum())])
        rows.append([part, "", "all classes", len(per), int(second.sum()), int(more.sum())])
    return rows


# --------------------------------------------------------------------------- the skeleton cache

def _cache_file(cache_dir: Path, path: Path) -> Path:
    st = path.stat()
    return cache_dir / f"{path.name.split('.', 1)[0]}-{st.st_size}-{int(st.st_mtime)}.npz"


def _atomic_savez(path: Path, **arrays) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".tmp.npz")
    os.close(fd)
    try:
        np.savez(tmp, **arrays)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def load_skeleton(path: str | Path, cache_dir: str | Path | None = None) -> Sample:
    """:func:`~.pku_mmd.read_skeleton`, through the ``.npz`` cache where ``cache_dir`` is given."""
    path = Path(path)
    if cache_dir is None:
        return read_skeleton(path)
    cached = _cache_file(Path(cache_dir), path)
    if cached.exists():
        with np.load(cached, allow_pickle=False) as z:
            data = z["data"]
        number, view = parse_video_name(path.name)
        return Sample(data=data, axes=SKELETON_AXES, modality="skeleton", dataset="pku_mmd", layout="ntu25",
                      camera=VIEWS.index(view) + 1, rate_hz=RATE_HZ, source=str(path),
                      extra={"person_present": np.any(data != 0, axis=(2, 3)), "video": number, "view": view})
    sample = read_skeleton(path)
    _atomic_savez(cached, data=sample.data)
    return sample


def load_skeletons(videos: Sequence[Video], cache_dir: str | Path | None = None) -> dict[str, Sample]:
    """Video name -> skeleton Sample for every video (cached, see :func:`load_skeleton`)."""
    return {v.name: load_skeleton(v.skeleton, cache_dir) for v in videos}


def labels_of(videos: Sequence[Video]) -> Mapping[str, PKULabels]:
    return {v.name: v.labels for v in videos}


__all__ = ["Video", "VideoProtocol", "skeleton_files", "subset_protocol", "validation_split", "instance_persons",
           "PERSON_HEADER", "person_statistics", "load_skeleton", "load_skeletons", "labels_of", "PROTOCOL_TITLES",
           "SUBSET_SUFFIX"]
