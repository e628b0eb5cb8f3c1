"""The one-shot pixel baseline: a cell's evaluation images as their own embeddings."""

import numpy as np
import pytest

from thesis_lib.data import registry
from thesis_lib.experiments import one_shot as dml
from thesis_lib.experiments import pixel_baseline as pb
from thesis_lib.metrics.one_shot import one_shot_evaluate
from thesis_lib.thesis.tables import load_tables
from thesis_lib.training.metric_learning import MetricLearningConfig

CONFIG = MetricLearningConfig(trunk="resnet18", max_epochs=1)


def _synthetic_utd(tmp_path, per_class=3):
    ds = registry.open_dataset("utd_mhad", tmp_path, allow_synthetic=True, seed=0)
    return dml.cap_per_class(ds, per_class, keep=dml.utd_references(ds))


def _spec(n_auxiliary=19, column="Fused"):
    return next(s for s in dml.TABLE_SPECS["5.3"] if s.n_auxiliary == n_auxiliary and s.column == column)


def test_the_baseline_is_the_nearest_reference_by_the_images_as_the_trunk_receives_them(tmp_path):
    ds = _synthetic_utd(tmp_path)
    spec = _spec()
    settings = dml.RunSettings(CONFIG, image_size=16, fused_scaling="per_modality")
    split = dml.split_for(spec, ds)
    bank = dml.ImageBank(ds)
    # by hand: the run's images (per-modality fused, 16 px), resized to 16 x 16, ImageNet-normalised, flattened
    images = bank.images("fused", "dense", 16, np.concatenate([split.queries, split.references]), "per_modality")
    mean, std = np.array([0.485, 0.456, 0.406]), np.array([0.229, 0.224, 0.225])

    def flat(i):
        import cv2

        img = cv2.resize(np.asarray(images[i]), (16, 16), interpolation=cv2.INTER_NEAREST) / 255.0
        return ((img - mean) / std).transpose(2, 0, 1).ravel()

    y = np.asarray(ds.labels)
    expected = one_shot_evaluate(np.stack([flat(i) for i in split.queries]), y[split.queries],
                                 np.stack([flat(i) for i in split.references]), y[split.references]).accuracy
    got = pb.pixel_baseline(spec, ds, settings, bank=bank)
    assert got == pytest.approx(expected, abs=1e-6)


def test_identical_images_within_a_class_give_a_perfect_baseline():
    rng = np.random.default_rng(0)
    protos = rng.integers(0, 256, size=(4, 8, 8, 3), dtype=np.uint8)
    labels = np.repeat(np.arange(4), 3)
    images = [protos[c] for c in labels]
    x = pb.pixel_embeddings(images, labels, np.arange(12), image_size=8, normalize=False)
    assert x.shape == (12, 3 * 8 * 8) and np.allclose(x[0], protos[0].transpose(2, 0, 1).ravel() / 255.0)
    refs, queries = np.array([0, 3, 6, 9]), np.setdiff1d(np.arange(12), [0, 3, 6, 9])
    assert one_shot_evaluate(x[queries], labels[queries], x[refs], labels[refs]).accuracy == 1.0


def test_rows_set_the_trained_cell_beside_its_baseline(tmp_path):
    ds = _synthetic_utd(tmp_path, per_class=2)
    spec = _spec(23, "Skl.")
    split = dml.split_for(spec, ds)
    res = dml.SpecResult(spec, [0.5], [], split, "synthetic", "final epoch", 1.0)
    (row,) = pb.pixel_rows({spec: res}, {spec: 0.75}, load_tables())
    assert row == ["5.3", "23 train / 4 val", "Skl.", 92.7, 50.0, 75.0, -25.0, 25.0, "synthetic"]
    assert pb.pixel_rows({spec: res}, {}, load_tables()) == []  # no baseline, no row
    assert len(row) == len(pb.PIXEL_HEADER)
