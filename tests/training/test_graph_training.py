"""Fusion-GCN training: config defaults, the DataModule, learning on a small synthetic set, throughput."""

import json
from pathlib import Path

import lightning as L
import numpy as np
import pytest
import torch

from thesis_lib.models.fusion import fusion_gcn
from thesis_lib.training.graph import (GraphDataModule, GraphTrainConfig, benchmark_throughput,
                                       fit_and_test)




def test_config_defaults_are_the_thesis_protocol():
    c = GraphTrainConfig()
    assert (c.max_epochs, c.batch_size, c.lr, c.weight_decay, c.restart_epochs) == (60, 8, 1e-3, 0.01, 20)
    assert c.selection == "last" and c.precision == "32-true"
    s = c.scaled(6)
    assert (s.max_epochs, s.restart_epochs) == (6, 2)
    with pytest.raises(ValueError):
        GraphTrainConfig(precision="16-mixed")
    with pytest.raises(ValueError):
        GraphTrainConfig(selection="best")


def two_class_set(n_per_class=24, t=12, v=22, seed=0):
    """Class 0: the right wrist and the IMU nodes oscillate along x; class 1: along y."""
    rng = np.random.default_rng(seed)
    n = 2 * n_per_class
    x = rng.normal(scale=0.3, size=(n, 3, t, v, 1)).astype(np.float32)
    y = np.repeat([0, 1], n_per_class)
    wave = np.sin(np.linspace(0, 4 * np.pi, t) + rng.uniform(0, np.pi, (n, 1)))
    for i in range(n):
        x[i, y[i], :, [10, 20, 21], 0] += 1.5 * wave[i][None, :]
    perm = rng.permutation(n)
    return x[perm], y[perm]


def test_datamodule_batches_and_disjoint_splits():
    x, y = two_class_set(4)
    dm = GraphDataModule(x, y, np.arange(5), [], np.arange(5, 8), batch_size=2)
    xb, yb, ib = next(iter(dm.test_dataloader()))
    assert xb.shape == (2, 3, 12, 22, 1) and xb.dtype == torch.float32
    np.testing.assert_array_equal(ib.numpy(), [5, 6])
    assert dm.num_classes == 2
    with pytest.raises(ValueError, match="overlap"):
        GraphDataModule(x, y, [0, 1], [1], [2])
    with pytest.raises(ValueError, match="N x C"):
        GraphDataModule(x[0], y, [0], [], [1])


def test_narrow_agcn_learns_two_synthetic_classes(one_thread):
    x, y = two_class_set()
    dm = GraphDataModule(x, y, np.arange(32), [], np.arange(32, 48), batch_size=8)
    model = lambda: fusion_gcn(2, "Skeleton + IMU (Center)", channels=(16, 16), strides=(1, 1))  # noqa: E731
    # lr 3e-3 (thesis: 1e-3): the narrow network leaves its initial plateau within the few steps
    config = GraphTrainConfig(max_epochs=15, restart_epochs=15, lr=3e-3, accelerator="cpu", devices=1)
    result = fit_and_test(dm, model, config)
    assert result.metrics["accuracy"] >= 0.9, result.metrics  # chance: 0.5
    assert result.selection == "final epoch (15)" and result.epochs_trained == 15
    assert sorted(result.indices.tolist()) == list(range(32, 48))
    assert result.confusion.sum() == 16 and result.log_dir == ""


def test_validation_selection_writes_csv_logs_and_result(tmp_path, one_thread):
    x, y = two_class_set(12)
    dm = GraphDataModule(x, y, np.arange(16), np.arange(16, 20), np.arange(20, 24), batch_size=8)
    L.seed_everything(0, verbose=False)
    model = fusion_gcn(2, "Skeleton + IMU (Center)", channels=(8,), strides=(1,))
    config = GraphTrainConfig(max_epochs=2, restart_epochs=1, selection="val", accelerator="cpu", devices=1,
                              precision="bf16-mixed")
    result = fit_and_test(dm, model, config, log_dir=tmp_path, run_name="run")
    assert result.selection.startswith("best validation accuracy (epoch ")
    assert result.precision == "bf16-mixed"
    assert (tmp_path / "run" / "metrics.csv").exists()
    saved = json.loads((tmp_path / "run" / "result.json").read_text())
    assert saved["config"]["selection"] == "val" and "accuracy" in saved["metrics"]
    assert not Path(saved["log_dir"]).is_absolute()  # results move between machines (outputs.portable_path)
    with pytest.raises(ValueError, match="validation"):
        fit_and_test(GraphDataModule(x, y, np.arange(16), [], np.arange(16, 24)), model, config)


def test_benchmark_throughput_reports_both_precisions(one_thread):
    out = benchmark_throughput(frames=8, steps=1, warmup=0, batch_size=2)
    assert set(out["sequences_per_s"]) == {"32-true", "bf16-mixed"}
    assert all(v > 0 for v in out["sequences_per_s"].values())
    assert out["input"]["shape_NxCxTxVxM"] == [2, 3, 8, 22, 1] and out["parameters"] == 3_456_631


def test_same_seed_same_scores(one_thread):
    x, y = two_class_set(8)
    dm = GraphDataModule(x, y, np.arange(10), [], np.arange(10, 16), batch_size=4)
    config = GraphTrainConfig(max_epochs=2, restart_epochs=2, accelerator="cpu", devices=1, seed=3)
    runs = [fit_and_test(dm, lambda: fusion_gcn(2, "Skeleton + IMU (Center)", channels=(8,)), config)
            for _ in range(2)]
    np.testing.assert_array_equal(runs[0].scores, runs[1].scores)
    other = fit_and_test(dm, lambda: fusion_gcn(2, "Skeleton + IMU (Center)", channels=(8,)),
                         GraphTrainConfig(max_epochs=2, restart_epochs=2, accelerator="cpu", devices=1, seed=4))
    assert not np.array_equal(runs[0].scores, other.scores)
