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


__all__ = ["REPRESENTATIONS", "RowSpec", "UTD_MHAD_ROWS", "utd_mhad_samples", "image_params", "ais_for",
           "build_images", "RowResult", "run_row"]
