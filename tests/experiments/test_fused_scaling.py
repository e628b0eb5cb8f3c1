"""The fused-image scaling ablation: the skeleton's share of the colour range, and the two scalings trained."""

import numpy as np
import pytest

from thesis_lib.data import registry
from thesis_lib.data.record import Record
from thesis_lib.data.sample import SIGNAL_AXES, SKELETON_AXES, Sample
from thesis_lib.experiments import fused_scaling as fs
from thesis_lib.experiments.signal_images import prepare
from thesis_lib.training.classification import TrainConfig


def _record(skeleton_span: float, imu_span: float, frames: int = 12) -> Record:
    rng = np.random.default_rng(0)
    skl = Sample(data=(rng.random((1, frames, 20, 3)) * skeleton_span).astype(np.float32), axes=SKELETON_AXES,
                 modality="skeleton", label=0, subject=1)
    imu = Sample(data=(rng.random((2 * frames, 6)) * imu_span).astype(np.float32), axes=SIGNAL_AXES,
                 modality="inertial", label=0, subject=1)
    return Record.of(skl, imu)


def test_whole_image_scaling_leaves_the_skeleton_a_sliver_and_per_modality_scaling_does_not():
    rec = _record(skeleton_span=1.0, imu_span=300.0)  # metres vs deg/s, as UTD-MHAD
    whole = fs.colour_span(fs.fused_samples([rec], "whole_image"))
    per = fs.colour_span(fs.fused_samples([rec], "per_modality"))
    assert whole["inertial"] == pytest.approx(1.0, abs=0.05) and whole["skeleton"] < 0.01
    assert per["skeleton"] == pytest.approx(1.0) and per["inertial"] == pytest.approx(1.0, abs=0.05)  # resampled
    # skeleton first, the IMU resampled to the skeleton's 12 frames, 60 + 6 signals
    (s,) = fs.fused_samples([rec], "per_modality")
    assert s.data.shape == (12, 66) and s.extra["fused"] == (("skeleton", 60), ("inertial", 6))
    assert 0.0 <= s.data.min() and s.data.max() <= 1.0


def test_unit_range_keeps_relations_within_a_modality():
    smp = _record(2.0, 1.0)["skeleton"]
    scaled = fs.unit_range(smp).data
    assert scaled.min() == 0.0 and scaled.max() == pytest.approx(1.0)
    ratio = (smp.data - smp.data.min()) / (scaled + 1e-12)  # one affine map for every joint: not per row
    assert np.allclose(ratio[scaled > 0.1], ratio[scaled > 0.1].flat[0], rtol=1e-4)
    const = smp.with_data(np.ones_like(smp.data))
    assert not fs.unit_range(const).data.any()
    with pytest.raises(ValueError, match="scaling must be one of"):
        fs.fused_samples([_record(1, 1)], "per_row")


def test_ablation_trains_each_scaling_on_held_out_training_subjects(tmp_path):
    ds = registry.open_dataset("utd_mhad", tmp_path / "none", allow_synthetic=True, scale=0.05, seed=0)
    prep = prepare(ds, "cross_subject", per_class=2)
    cfg = TrainConfig(arch="efficientnet_lite0", weights_path=None, max_epochs=1, min_epochs=1, batch_size=8,
                      num_workers=0, accelerator="cpu", devices=1, early_stopping_patience=None)
    res = fs.ablation(prep, cfg, image_size=16, seeds=[0], log_dir=tmp_path)
    assert [r.scaling for r in res] == list(fs.SCALINGS)
    assert all(len(r.accuracies) == 1 and 0.0 <= r.accuracies[0] <= 1.0 for r in res)
    assert res[1].span["skeleton"] == pytest.approx(1.0)
    table = fs.rows(res)
    assert [row[0] for row in table] == list(fs.SCALINGS) and len(table[0]) == len(fs.HEADER)


def test_the_command_line_explains_itself(capsys):
    from thesis_lib.__main__ import main

    with pytest.raises(SystemExit) as exit_:
        main(["ablate", "fused-scaling", "--help"])
    assert exit_.value.code == 0
    out = capsys.readouterr().out
    assert "--seeds" in out and "--val-fraction" in out and "training subjects held out" in out
