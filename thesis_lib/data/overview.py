"""Dataset overviews: counts per split and class, sequence lengths (notebook 00, Table 3.2)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np

from .sample import Sample


@dataclass(frozen=True)
class Overview:
    """What Table 3.2 lists about a dataset, computed from its samples or metadata."""

    name: str
    n_samples: int
    n_classes: int
    n_subjects: int | None
    n_setups: int | None
    frames: np.ndarray  # sequence length of every sample (empty where unknown)

    def length_stats(self) -> dict[str, float]:
        if self.frames.size == 0:
            return {}
        return {"min": int(self.frames.min()), "median": float(np.median(self.frames)),
                "max": int(self.frames.max())}


def _distinct(values) -> int | None:
    vals = [v for v in values if v is not None]
    return len(set(vals)) if vals else None


def overview_of_samples(name: str, samples: Sequence[Sample]) -> Overview:
    """Counts from sample records; setups are counted from ``setup``, else ``camera``."""
    setups = [s.setup for s in samples]
    if all(v is None for v in setups):
        setups = [s.camera for s in samples]
    return Overview(name, len(samples), _distinct(s.label for s in samples) or 0,
                    _distinct(s.subject for s in samples), _distinct(setups),
                    np.array([s.n_frames for s in samples], dtype=int))


def overview_of_columns(name: str, label, subject=None, setup=None, frames=None) -> Overview:
    """Counts from metadata columns (e.g. the NTU statistics table) without loading any sequence."""
    label = np.asarray(label)
    return Overview(name, int(label.size), int(np.unique(label).size),
                    None if subject is None else int(np.unique(subject).size),
                    None if setup is None else int(np.unique(setup).size),
                    np.asarray(frames if frames is not None else [], dtype=int))


def class_counts(labels, n_classes: int | None = None) -> np.ndarray:
    """Samples per zero-based class id."""
    labels = np.asarray(labels, dtype=int)
    return np.bincount(labels, minlength=n_classes or (labels.max() + 1 if labels.size else 0))
