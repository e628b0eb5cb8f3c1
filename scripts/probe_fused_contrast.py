"""Chapter 5 diagnostic: which rows of the fused one-shot images carry their contrast.

Table 5.3's fused column (S_fused = (S_imu | S_skl), dense, notebook 04) lies 6-29 pp below the thesis
on the smaller auxiliary sets, and below the skeleton column alone, although its images hold the
skeleton image's rows. This script renders every UTD-MHAD sample's fused image as notebook 04's
training sees it (the dense image at ``--size`` px along time, resized nearest to the square input by
the library's ``SignalImageDataset``) and prints, per fused scaling, how much of the between-sample
pixel variance (the squared distances between images) and of the within-image contrast along time
the IMU rows and the skeleton rows carry (``thesis_lib.representations.contrast``). One JSON line
per scaling; no training. ``--pixels`` adds, per column, the one-shot accuracy with the images' own
pixels as the embeddings, on Table 5.3's rows and on the search's validation classes.

    python scripts/probe_fused_contrast.py [--size 32] [--pixels]

Measured at the commit that adds it (2-core AMD EPYC, one thread, seconds):
- At 32 px the IMU's 2 of the fused image's 22 rows (3 of its 32 pixel rows) carry 61 % of the
  between-sample variance under the default's ``per_modality`` scaling, and the gyroscope row's
  contrast along time is ~10x a skeleton row's (0.61 against 0.062, ImageNet-normalised units); the
  accelerometer row is one flat level per sample (0.005), a level that varies between samples (the
  sensor's orientation). Under the thesis's ``whole_image`` the skeleton rows have no contrast along
  time at all (0.001).
- ``--pixels``, Table 5.3 with raw pixels as embeddings (no training; 23/4 ... 3/24): skeleton 100.0 /
  91.9 / 84.3 / 76.5 / 68.2 / 63.8, inertial per sensor 99.2 / 65.0 / 62.4 / 55.5 / 52.7 / 50.1, fused
  per modality 94.3 / 68.7 / 65.9 / 60.9 / 51.4 / 46.8, against the trained cells of
  ``results/default`` (skeleton 92.4 / 76.6 / 71.4 / 57.9 / 49.9 / 45.1, fused 92.7 / 70.3 / 63.0 / 46.8
  / 35.8 / 23.8) and the thesis's (skeleton 92.7 / 74.8 / 81.1 / 77.7 / 57.2 / 59.4). On the small
  auxiliary sets the trained embedding falls *below* the images it starts from, the fused one most.
  The same holds on validation classes (actions 1-23 less n held out, draws 0-5 of the search,
  pixels against the epochs table's chosen runs): skeleton 55.0 / 60.0 / 63.2 with 20 / 16 / 12 held
  out against 40.0 / 48.6 / 58.1 trained on the other 3 / 7 / 11; with 8 held out 67.0 against the
  recipe's 70.4, where training starts to pay.
- Training, for comparison (``probe_one_shot_recipe.py --recipe "{name: R18 32px 10ep, trunk: resnet18,
  image_size: 32, epochs: 10}" --modality fused --draws 0 1 2 3 4 5``): on 15 training classes the
  fused images score 72.8 (71.7 / 65.4 / 68.5 / 71.8 / 83.9 / 75.4), beside the skeleton images' 70.4
  on the same draws: with enough classes the trunk learns to use the skeleton rows, with 3-7 it does
  not (the epochs table's fused 29.2 / 35.7 against skeleton 40.0 / 48.6 after one epoch at 3 / 7).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import time

import numpy as np

from thesis_lib.data import one_shot as protocols
from thesis_lib.data import registry
from thesis_lib.experiments import one_shot as dml
from thesis_lib.experiments.pixel_baseline import pixel_baseline, pixel_embeddings
from thesis_lib.representations import render
from thesis_lib.representations.contrast import temporal_contrast, variance_share
from thesis_lib.representations.scaling import FUSED_SCALINGS
from thesis_lib.training.classification import SignalImageDataset
from thesis_lib.training.metric_learning import MetricLearningConfig


def as_trained(images: list[np.ndarray], size: int) -> np.ndarray:
    """The images as the default's trunk (ResNet-18) receives them: resized and normalised (ImageNet
    mean and std per channel) by the training dataset, N x H x W x 3."""
    flat = pixel_embeddings(images, np.zeros(len(images), dtype=np.int64), np.arange(len(images)), image_size=size,
                            normalize=dml.trunk_from("resnet18")[2])
    return flat.reshape(len(images), 3, size, size).transpose(0, 2, 3, 1)


def row_groups(parts: dict[str, int], size: int) -> dict[str, np.ndarray]:
    """The pixel rows of each part after the dataset's resize: a row-id image goes through the same resize."""
    height = sum(parts.values())
    ids = np.repeat(np.arange(height, dtype=np.uint8)[:, None, None], 3, axis=2).repeat(4, axis=1)
    resized = SignalImageDataset([ids], np.zeros(1, dtype=np.int64), [0], image_size=size, normalize=False)[0][0].numpy()
    source = np.rint(resized[0, :, 0] * 255).astype(int)
    bounds = np.cumsum([0, *parts.values()])
    return {name: np.flatnonzero((source >= lo) & (source < hi)) for name, lo, hi in zip(parts, bounds[:-1], bounds[1:])}


def pixel_settings(size: int, **scaling) -> dml.RunSettings:
    """Notebook 04's default trunk settings (ResNet-18's input normalisation) at ``size`` px for every modality."""
    trunk, weights, normalize = dml.trunk_from("resnet18")
    config = MetricLearningConfig(trunk=trunk, weights_path=weights, normalize=normalize)
    return dml.RunSettings(config, image_size=size, **scaling)


def pixel_one_shot(dataset, settings: dml.RunSettings, column: str, bank: dml.ImageBank) -> dict[int, float]:
    """Table 5.3's column with pixel embeddings (%), by auxiliary classes: notebook 04's pixel baseline at
    this script's size. Nothing is trained or chosen, so the evaluation split serves."""
    return {s.n_auxiliary: round(100 * pixel_baseline(s, dataset, settings, bank=bank), 1)
            for s in dml.specs(["5.3"]) if s.column == column}


def pixel_validation(dataset, settings: dml.RunSettings, modality: str, bank: dml.ImageBank,
                     held_out=(8, 12, 16, 20), draws=range(6)) -> dict:
    """The same on the search's validation classes (actions 1-23 less n held out, its draws): mean and
    per draw, to set beside the search's and the epochs table's trained runs."""
    labels = np.asarray(dataset.labels)
    spec = dataclasses.replace(dml.search_spec(), modality=modality)
    split = dml.split_for(spec, dataset)
    out = {}
    for n in held_out:
        accs = [round(100 * pixel_baseline(spec, dataset, settings, bank=bank, split=protocols.carve_validation_classes(
            split, labels, dataset.meta["subject"], dataset.meta["replication"], n, int(d))[1]), 1) for d in draws]
        out[n] = {"mean": round(float(np.mean(accs)), 1), "per_draw": accs}
    return out


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--size", type=int, default=32, help="image size (px), as notebook 04's fused runs (default 32)")
    ap.add_argument("--data-root", default=None, help="data folder (default: $THESIS_DATA_ROOT, else ../shared/data)")
    ap.add_argument("--pixels", action="store_true",
                    help="also the one-shot accuracy with raw pixels as embeddings, per column: Table 5.3's rows "
                         "and the search's validation classes")
    args = ap.parse_args(argv)
    utd = registry.open_dataset("utd_mhad", args.data_root, require_real=True)
    for scaling in FUSED_SCALINGS:
        t0 = time.perf_counter()
        images, parts = [], None
        for record in utd.records:
            sample = dml.modality_sample(record, "fused", fused_scaling=scaling)
            images.append(render("dense", sample, **dml.render_params("dense", args.size)))
            # dense rows are channel triples: the IMU's 6 channels are its first 2 rows
            rows = {m: n // 3 for m, n in sample.extra["fused"]}
            if parts is not None and rows != parts:
                raise ValueError(f"{sample.name}: fused parts {rows}, others {parts}")
            parts = rows
        x = as_trained(images, args.size)
        groups = row_groups(parts, args.size)
        print(json.dumps({
            "fused_scaling": scaling, "size": args.size, "samples": len(images),
            "image_rows": parts, "pixel_rows": {k: int(len(v)) for k, v in groups.items()},
            "variance_share": {k: round(v, 3) for k, v in variance_share(x, groups).items()},
            "temporal_contrast": {k: round(v, 4) for k, v in temporal_contrast(x, groups).items()},
            "imu_rows_temporal_contrast": [round(temporal_contrast(x, {"r": groups["inertial"][[i]]})["r"], 4)
                                           for i in range(len(groups["inertial"]))],
            "seconds": round(time.perf_counter() - t0, 1)}))
    if args.pixels:
        columns = {"skeleton": ("Skl.", "skeleton", {}),
                   "inertial per_sensor": ("Inertial", "inertial", {"inertial_scaling": "per_sensor"}),
                   "inertial whole_image": ("Inertial", "inertial", {"inertial_scaling": "whole_image"}),
                   **{f"fused {f}": ("Fused", "fused", {"fused_scaling": f}) for f in FUSED_SCALINGS}}
        bank = dml.ImageBank(utd)
        for name, (column, modality, scaling) in columns.items():
            settings = pixel_settings(args.size, **scaling)
            print(json.dumps({"pixel_one_shot": name, "size": args.size,
                              "table_5_3_by_auxiliary_classes": pixel_one_shot(utd, settings, column, bank),
                              "validation_by_held_out_classes": pixel_validation(utd, settings, modality, bank)}))


if __name__ == "__main__":
    main()
