"""Why the fused rows of Table 3.4 lag: the value scaling of the dense fused image, measured.

§3.3.2 normalises the dense image "over the whole image to preserve the relative magnitude of the
signals". In a fused skeleton + IMU image of UTD-MHAD the IMU (accelerometer in g, gyroscope in
deg/s, spans of hundreds) sets that range, and the skeleton (metres, spans of about one) is left
with a sliver of the colour range. This module measures the sliver (:func:`colour_span`) and runs
the ablation (:func:`ablation`): the thesis's whole-image scaling against each modality scaled
to [0, 1] over all of its values *before* fusion (per recording; the relations between the joints,
or between the IMU axes, stay as they are, so it is not the per-row normalisation the thesis
rejected). Both are scored on training subjects held out of the training split, never on the
test subjects, so the ablation can decide a default without touching Table 3.4's test split.

Kept apart from ``representations/fusion.py`` and ``signal_images.py`` on purpose: it scales the
samples before they reach the unchanged fusion and renderer.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np

from ..data.record import Record
from ..data.sample import Sample
from .base import percent

SCALINGS = ("whole_image", "per_modality")  # the thesis's, and the ablation's
MODALITIES = ("skeleton", "inertial")  # S_fused = (S_skeleton | S_inertial), as Table 3.4's fused rows


def unit_range(sample: Sample) -> Sample:
    """``sample`` min-max scaled to [0, 1] over all of its values (a constant one becomes 0)."""
    data = np.asarray(sample.data, dtype=np.float32)
    lo, hi = float(np.nanmin(data)), float(np.nanmax(data))
    scaled = (data - lo) / (hi - lo) if hi > lo else np.zeros_like(data)
    return sample.with_data(scaled.astype(np.float32))


def fused_samples(records: Sequence[Record], scaling: str) -> list[Sample]:
    """The dense fused samples of Table 3.4 (skeleton then IMU, the IMU resampled to the skeleton's
    frames), with each modality brought to [0, 1] first where ``scaling`` is ``per_modality``."""
    from ..representations.fusion import fuse_samples

    if scaling not in SCALINGS:
        raise ValueError(f"scaling must be one of {SCALINGS}, not {scaling!r}")
    prep = unit_range if scaling == "per_modality" else (lambda s: s)
    return [fuse_samples([prep(r[m]) for m in MODALITIES], length="first") for r in records]


def colour_span(samples: Sequence[Sample]) -> dict[str, float]:
    """Per modality, the mean share of a fused image's value range that its signals occupy (the
    renderer maps the whole range to the colour scale): ~1.0 for the one that sets the range."""
    shares: dict[str, list[float]] = {}
    for s in samples:
        data = np.asarray(s.data, dtype=np.float64)
        full = float(data.max() - data.min()) or 1.0
        start = 0
        for modality, n in s.extra["fused"]:
            part = data[:, start:start + n]
            shares.setdefault(modality, []).append(float(part.max() - part.min()) / full)
            start += n
    return {m: float(np.mean(v)) for m, v in shares.items()}


@dataclass
class AblationResult:
    scaling: str
    accuracies: list[float]  # validation accuracy per seed, in [0, 1]
    span: dict[str, float]  # colour_span of the images
    seconds: float

    @property
    def mean(self) -> float:
        return float(np.mean(self.accuracies))

    @property
    def std(self) -> float:
        return float(np.std(self.accuracies, ddof=1)) if len(self.accuracies) > 1 else 0.0


def ablation(prepared, config, *, image_size: int, seeds: Sequence[int], log_dir: str | Path,
             val_fraction: float = 0.25, seed: int = 0, scalings: Sequence[str] = SCALINGS) -> list[AblationResult]:
    """Dense fused images under each scaling, trained on the training subjects less the held-out
    ones (``holdout`` by subject) and scored on those, once per seed (final epoch)."""
    import dataclasses
    import time

    from ..data.splits import holdout
    from ..progress import steps
    from .signal_images import build_images, run_row

    groups = prepared.groups
    by = "group" if groups is not None and len(np.unique(groups[prepared.train])) > 1 else "stratified"
    fit_idx, val_idx = holdout(prepared.train, prepared.labels, fraction=val_fraction, seed=seed, by=by, groups=groups)
    cfg = dataclasses.replace(config, selection="last")
    out = []
    for scaling in steps(list(scalings), "Fused scaling ablation", label=str):
        t0 = time.perf_counter()
        samples = fused_samples(prepared.records, scaling)
        images = build_images(samples, "dense", image_size, "", cache_root=None)  # in memory: no cache key clash
        res = run_row(f"fused {scaling}", images, prepared.labels, fit_idx, [], val_idx, cfg, seeds=list(seeds),
                      log_dir=Path(log_dir) / "fused_scaling", image_size=image_size,
                      num_classes=prepared.num_classes, class_names=prepared.class_names)
        out.append(AblationResult(scaling, [r.metrics["accuracy"] for r in res.runs], colour_span(samples),
                                  time.perf_counter() - t0))
    return out


HEADER = ("scaling", "skeleton share of the colour range", "inertial share", "validation accuracy", "std", "seeds",
          "seconds")


def rows(results: Sequence[AblationResult]) -> list[list]:
    """The ablation as a table (%)."""
    return [[r.scaling, round(percent(r.span.get("skeleton", float("nan"))), 1),
             round(percent(r.span.get("inertial", float("nan"))), 1), round(percent(r.mean), 1),
             round(percent(r.std), 1), len(r.accuracies), round(r.seconds, 1)] for r in results]


__all__ = ["SCALINGS", "MODALITIES", "unit_range", "fused_samples", "colour_span", "AblationResult", "ablation",
           "HEADER", "rows"]
