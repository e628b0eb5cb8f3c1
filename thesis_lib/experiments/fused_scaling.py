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

The scaling itself is :mod:`thesis_lib.representations.scaling`; notebook 02 applies the one this
ablation chooses to Table 3.4's fused rows through ``fused_scaling`` (``signal_images.row_samples``).

Measured on real UTD-MHAD (``python -m thesis_lib ablate fused-scaling``: notebook 02's chosen
recipe, ImageNet Lite0, 64 px, 20 epochs, AdamW 1e-3 one-cycle, batch 32; 3 seeds; validation =
the training subjects' 25 % held out by subject; one thread): the skeleton occupies 1.0 %
of the colour range under whole-image scaling; validation accuracy 52.2 +- 6.9 % whole-image vs
88.6 +- 1.4 % per-modality (about 5.7 min per scaling).
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np

from ..data.record import Record
from ..data.sample import Sample
from ..representations.scaling import FUSED_SCALINGS, scale_parts, unit_range
from .base import percent

SCALINGS = FUSED_SCALINGS  # the thesis's, and the ablation's
MODALITIES = ("skeleton", "inertial")  # S_fused = (S_skeleton | S_inertial), as Table 3.4's fused rows


def fused_samples(records: Sequence[Record], scaling: str) -> list[Sample]:
    """The dense fused samples of Table 3.4 (skeleton then IMU, the IMU resampled to the skeleton's
    frames), with each modality brought to [0, 1] first where ``scaling`` is ``per_modality``."""
    from ..representations.fusion import fuse_samples

    return [fuse_samples(scale_parts([r[m] for m in MODALITIES], scaling), length="first") for r in records]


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
        return self._mean_std()[0]

    @property
    def std(self) -> float:
        return self._mean_std()[1]

    def _mean_std(self) -> tuple[float, float]:
        # imported here: training.classification pulls in torch, which `ablate --help` need not load
        from ..training.classification import mean_std

        return mean_std(self.accuracies)


def ablation(prepared, config, *, image_size: int, seeds: Sequence[int], log_dir: str | Path,
             val_fraction: float = 0.25, seed: int = 0, scalings: Sequence[str] = SCALINGS) -> list[AblationResult]:
    """Dense fused images under each scaling, trained on the training subjects less the held-out
    ones (``holdout`` by subject) and scored on those, once per seed (final epoch)."""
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


# -- command line: python -m thesis_lib ablate fused-scaling ------------------------------------------

def configure(parser) -> None:
    parser.description = ("Ablations that explain a gap to the thesis, on validation splits carved from the "
                          "training data (never the test split); prints the table as JSON.")
    sub = parser.add_subparsers(dest="ablation", required=True)
    p = sub.add_parser("fused-scaling", help="Table 3.4's dense fused rows: whole-image vs per-modality value scaling")
    p.add_argument("--data-root", default=None, help="folder with utd_mhad/ (default: $THESIS_DATA_ROOT, else ../shared/data)")
    p.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2], help="training seeds (default: 0 1 2)")
    p.add_argument("--epochs", type=int, default=20, help="epochs per run (default: 20, notebook 02's recipe)")
    p.add_argument("--image-size", type=int, default=64, help="square input in px (default: 64)")
    p.add_argument("--arch", default="efficientnet_lite0", help="classifier (default: efficientnet_lite0)")
    p.add_argument("--weights", default="imagenet", help="'imagenet' (the Lite wheel), a local state dict, or 'none'")
    p.add_argument("--val-fraction", type=float, default=0.25, help="training subjects held out (default: 0.25)")


def run(args) -> int:
    import json

    from ..data import registry
    from ..training.classification import TrainConfig
    from .signal_images import prepare

    utd = prepare(registry.open_dataset("utd_mhad", args.data_root, require_real=True), "cross_subject")
    cfg = TrainConfig(arch=args.arch, weights_path=None if args.weights == "none" else args.weights,
                      max_epochs=args.epochs, min_epochs=args.epochs, optimizer="adamw", lr=1e-3, schedule="onecycle",
                      weight_decay=0.01, batch_size=32, selection="last", recalibrate_bn=True, num_workers=0,
                      early_stopping_patience=None)
    import tempfile

    with tempfile.TemporaryDirectory() as logs:
        res = ablation(utd, cfg, image_size=args.image_size, seeds=args.seeds, log_dir=logs,
                       val_fraction=args.val_fraction)
    print(json.dumps({"header": list(HEADER), "rows": rows(res)}, indent=1))
    return 0


__all__ = ["SCALINGS", "MODALITIES", "unit_range", "fused_samples", "colour_span", "AblationResult", "ablation",
           "HEADER", "rows", "configure", "run"]
