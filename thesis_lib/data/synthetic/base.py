"""Lazy, index-deterministic SYNTHETIC datasets and the metadata grid they share.

A synthetic dataset is a sequence of :class:`~thesis_lib.data.sample.Sample` records made on
demand: ``ds[i]`` depends only on ``(seed, i)`` (through ``np.random.default_rng([seed, stream, i])``),
so creating a dataset costs nothing, any index can be generated alone, in any order, in any
process, and iterating streams one sample at a time.

:class:`MetaGrid` maps an index to the metadata the real datasets carry (label, subject,
setup, camera/view, replication), one-based like the real file names, so the official
protocols (cross-subject, cross-view, cross-setup, one-shot) apply unchanged. A *session* is a
(setup, subject) pair, like one NTU RGB+D recording session: session ``j`` is setup
``j % n_setups + 1`` with subject ``j % n_subjects + 1``. Within a class, the ``k``-th sample is
camera ``k % n_cameras``, session ``(k // n_cameras) % n_sessions`` and replication
``k // (n_cameras * n_sessions)``; balanced datasets interleave classes (``label = i % n_classes``),
so any prefix, e.g. a scaled-down preset, holds every class, several subjects and every camera.
"""

from __future__ import annotations

import operator
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

#: rng streams, so different uses of one (seed, index) never share random numbers.
STREAM_SAMPLE, STREAM_SUBJECT, STREAM_VIEW, STREAM_SETUP, STREAM_NOISE, STREAM_SENSOR = 0, 1, 2, 3, 4, 5


@dataclass(frozen=True)
class MetaGrid:
    """Which (label, subject, setup, camera, replication) each index has.

    ``n_samples`` defaults to the full balanced grid ``n_classes * n_cameras * n_sessions *
    n_replications``; ``class_counts`` instead gives each class its own count (classes then come
    in blocks). ``split_period`` gives an ``80/20``-style split for datasets that define one:
    the within-class sample ``k`` is ``"test"`` when ``k % split_period == split_period - 1``.
    """

    n_classes: int
    n_subjects: int = 1
    n_setups: int = 1
    n_cameras: int = 1
    n_replications: int = 1
    n_sessions: int | None = None
    n_samples: int | None = None
    class_counts: tuple[int, ...] | None = None
    split_period: int | None = None

    def __post_init__(self):
        for f in ("n_classes", "n_subjects", "n_setups", "n_cameras", "n_replications"):
            if getattr(self, f) < 1:
                raise ValueError(f"{f} must be >= 1, got {getattr(self, f)}")
        if self.class_counts is not None:
            if len(self.class_counts) != self.n_classes or min(self.class_counts) < 1:
                raise ValueError(f"class_counts must give {self.n_classes} positive counts")
            if max(self.class_counts) > self.per_class_capacity:
                raise ValueError(f"a class count {max(self.class_counts)} exceeds cameras x sessions x replications "
                                 f"= {self.per_class_capacity}")
        elif self.n_samples is not None and not 1 <= self.n_samples <= self.capacity:
            raise ValueError(f"n_samples must lie in 1..{self.capacity} (the full grid), got {self.n_samples}")

    @property
    def sessions(self) -> int:
        return self.n_sessions or max(self.n_subjects, self.n_setups)

    @property
    def per_class_capacity(self) -> int:
        return self.n_cameras * self.sessions * self.n_replications

    @property
    def capacity(self) -> int:
        return self.n_classes * self.per_class_capacity

    def __len__(self) -> int:
        if self.class_counts is not None:
            return int(sum(self.class_counts))
        return self.n_samples if self.n_samples is not None else self.capacity

    @cached_property
    def _starts(self) -> np.ndarray:
        return np.concatenate([[0], np.cumsum(self.class_counts)])

    def cells(self, i: Any) -> dict[str, Any]:
        """Metadata of index ``i`` (an int or an integer array): label (zero-based), subject, setup,
        camera, replication (one-based) and ``k``, the sample's rank within its class."""
        if self.class_counts is not None:
            label = np.searchsorted(self._starts, i, side="right") - 1
            k = i - self._starts[label]
        else:
            label, k = i % self.n_classes, i // self.n_classes
        camera = k % self.n_cameras
        session = (k // self.n_cameras) % self.sessions
        return {"label": label, "subject": session % self.n_subjects + 1, "setup": session % self.n_setups + 1,
                "camera": camera + 1, "replication": k // (self.n_cameras * self.sessions) + 1, "k": k}

    def split_of(self, k: Any) -> Any:
        if self.split_period is None:
            return None
        return np.where(k % self.split_period == self.split_period - 1, "test", "train")


class SyntheticDataset(Sequence):
    """Base of every generator: length, indexing, streaming iteration and vectorised metadata.

    Subclasses set ``modality`` and implement ``_make(i, cells) -> Sample``.
    """

    modality: str = ""

    def __init__(self, grid: MetaGrid, seed: int, name: str, class_names: Sequence[str]):
        self.grid = grid
        self.seed = int(seed)
        self.name = name
        self.class_names = tuple(class_names)
        if len(self.class_names) != grid.n_classes:
            raise ValueError(f"{len(self.class_names)} class names for {grid.n_classes} classes")

    def __len__(self) -> int:
        return len(self.grid)

    def _index(self, i: Any) -> int:
        i = operator.index(i)
        n = len(self)
        if i < 0:
            i += n
        if not 0 <= i < n:
            raise IndexError(f"index {i} out of range for {self.name} of length {n}")
        return i

    def __getitem__(self, i):
        if isinstance(i, slice):
            return [self[j] for j in range(*i.indices(len(self)))]
        i = self._index(i)
        return self._make(i, self.metadata(i))

    def __iter__(self) -> Iterator:
        for i in range(len(self)):  # one at a time: memory does not grow with the dataset
            yield self[i]

    def rng(self, i: int, stream: int = STREAM_SAMPLE) -> np.random.Generator:
        """The generator of index ``i``; depends only on (seed, stream, i)."""
        return np.random.default_rng([self.seed, stream, i])

    def metadata(self, i: int) -> dict[str, Any]:
        i = self._index(i)
        cells = {k: int(v) for k, v in self.grid.cells(i).items()}
        split = self.grid.split_of(cells["k"])
        cells["split"] = None if split is None else str(split)
        return cells

    @cached_property
    def meta(self) -> dict[str, np.ndarray]:
        """Metadata of every index as arrays (label, subject, setup, camera, replication[, split]),
        computed without generating a sample: protocols and splits select indices from these."""
        cells = self.grid.cells(np.arange(len(self)))
        out = {k: np.asarray(v, dtype=np.int64) for k, v in cells.items() if k != "k"}
        split = self.grid.split_of(cells["k"])
        if split is not None:
            out["split"] = split
        return out

    def _make(self, i: int, cells: dict[str, Any]):
        raise NotImplementedError

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.name!r}, {len(self)} samples, {self.grid.n_classes} classes, seed={self.seed})"
