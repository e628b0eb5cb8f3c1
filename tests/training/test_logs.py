"""A repeated run replaces its log folder's record instead of appending to it (training.logs)."""

import warnings

import numpy as np

from thesis_lib.models.fusion import fusion_gcn
from thesis_lib.training.graph import GraphDataModule, GraphTrainConfig, fit_and_test
from thesis_lib.training.logs import fresh_run_dir


def test_fresh_run_dir_removes_only_what_a_run_writes(tmp_path):
    run = tmp_path / "run"
    (run / "checkpoints").mkdir(parents=True)
    (run / "checkpoints" / "best-epoch=3.ckpt").write_text("old")
    for name in ("metrics.csv", "hparams.yaml", "result.json", "notes.txt"):
        (run / name).write_text("old")
    assert fresh_run_dir(run) == run
    assert sorted(p.name for p in run.iterdir()) == ["notes.txt"]  # a reader's own file stays
    assert fresh_run_dir(tmp_path / "new").is_dir()


def test_fresh_run_dir_leaves_the_folder_alone_on_other_ranks(tmp_path, monkeypatch):
    (tmp_path / "metrics.csv").write_text("rank 0 is writing this")
    monkeypatch.setenv("LOCAL_RANK", "1")
    fresh_run_dir(tmp_path)
    assert (tmp_path / "metrics.csv").exists()


def test_rerun_into_the_same_log_dir_warns_nothing_and_rewrites_the_record(tmp_path, one_thread):
    g = np.random.default_rng(0)
    x = g.normal(size=(12, 3, 8, 20, 1)).astype(np.float32)
    y = np.arange(12) % 2
    dm = GraphDataModule(x, y, np.arange(8), [], np.arange(8, 12), batch_size=4)
    model = lambda: fusion_gcn(2, "Skeleton", channels=(8,), strides=(1,))  # noqa: E731
    for epochs in (1, 2):
        config = GraphTrainConfig(max_epochs=epochs, restart_epochs=2, accelerator="cpu", devices=1)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            fit_and_test(dm, model, config, log_dir=tmp_path, run_name="run")
        assert not [w for w in caught if "exists and is not empty" in str(w.message)]
    rows = (tmp_path / "run" / "metrics.csv").read_text().strip().splitlines()
    assert len(rows) == 1 + 2  # header + the second run's two epochs, nothing of the first
