"""The one-shot accuracy of an embedder that learnt nothing: the signal images' own pixels.

A nearest-neighbour baseline for the UTD-MHAD cells of Tables 5.3-5.5, which the thesis does not
give. A cell's evaluation images, exactly as its trained model receives them (the run's image size
and scalings, resized and normalised by the training dataset), are flattened and used as the
embeddings; the one-shot rule and distance are the trained cells'
(:func:`thesis_lib.metrics.one_shot.one_shot_evaluate`). Nothing is trained or chosen, so the number
is read on the evaluation split itself without selecting anything on it. Where a trained cell lies
below its baseline, the trained embedder separates the evaluation classes worse than their pixels do.
On validation classes the randomly initialised embedder already does so before training, and a few
auxiliary classes win back only part of it (``scripts/probe_fused_contrast.py --pixels`` and
``scripts/probe_one_shot_recipe.py``, whose docstrings hold the numbers).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from ..metrics.one_shot import one_shot_evaluate
from ..training.classification import SignalImageDataset
from .base import percent
from .one_shot import ImageBank, OneShotSpec, RunSettings, SpecResult, regenerable, split_for


def pixel_embeddings(images, labels, indices: Sequence[int], *, image_size: int, normalize: bool) -> np.ndarray:
    """``len(indices) x (3 * image_size**2)``: each image as the training dataset hands it to the trunk."""
    ds = SignalImageDataset(images, labels, indices, image_size=image_size, normalize=normalize)
    return np.stack([ds[i][0].numpy().ravel() for i in range(len(ds))])


def pixel_baseline(spec: OneShotSpec, dataset, settings: RunSettings, *, bank: ImageBank | None = None,
                   split=None) -> float:
    """One-shot accuracy in [0, 1] of ``spec``'s evaluation split with pixel embeddings (see the module doc)."""
    ok, why = regenerable(spec, dataset)
    if not ok:
        raise ValueError(f"Table {spec.table} {spec.row}: {why}")
    bank = bank or ImageBank(dataset)
    split = split or split_for(spec, dataset)
    labels = np.asarray(dataset.labels, dtype=np.int64)
    size = settings.image_size_for(spec.modality)  # a run's evaluation images have its training size
    images = bank.images(spec.evaluation_modality or spec.modality, spec.kind, size,
                         np.concatenate([split.queries, split.references]), settings.fused_scaling,
                         settings.inertial_scaling)
    kw = dict(image_size=size, normalize=settings.config.normalize)
    queries = pixel_embeddings(images, labels, split.queries, **kw)
    references = pixel_embeddings(images, labels, split.references, **kw)
    return one_shot_evaluate(queries, labels[split.queries], references, labels[split.references],
                             normalize=settings.config.normalize_embeddings).accuracy


PIXEL_HEADER = ("table", "row", "column", "thesis", "regenerated", "pixels (no training)", "regenerated - pixels",
                "chance", "source")


def pixel_rows(results: Mapping[OneShotSpec, SpecResult], baselines: Mapping[OneShotSpec, float],
               thesis_tables) -> list[list]:
    """Per cell (%): the printed value, the trained result, the pixel baseline and their difference."""
    rows = []
    for s, r in results.items():
        if s not in baselines:
            continue
        t = thesis_tables.get(s.table)
        ours, pixels = round(percent(r.mean), 1), round(percent(baselines[s]), 1)
        rows.append([s.table, s.row, s.column, t.cell(s.row, s.column) if t is not None else None, ours, pixels,
                     round(ours - pixels, 1), round(percent(r.chance), 1), r.source])
    return rows


__all__ = ["pixel_embeddings", "pixel_baseline", "PIXEL_HEADER", "pixel_rows"]
