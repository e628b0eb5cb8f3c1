import numpy as np
import pytest
from thesis_lib.thesis.tables import load_tables
from thesis_lib.training import protocols
from thesis_lib.training import signal_images as si


def test_every_row_name_is_a_thesis_row():
    tables = load_tables()
    for table, specs in si.TABLE_ROWS.items():
        assert {s.row for s in specs} <= set(tables[table].row_names), table
        for column in si.TABLE_COLUMNS.get(table, {}):
            assert column in tables[table].columns
    assert len(si.UTD_MHAD_ROWS) == 12 and len({s.row for s in si.UTD_MHAD_ROWS}) == 12
    for (row, column), _ in si.SUMMARY_3_11.items():
        assert tables["3.11"].has_cell(row, column)


def test_thesis_config_and_cpu_scaling():
    thesis = si.train_config(epochs=None, selection="val")
    assert (thesis.optimizer, thesis.lr, thesis.min_epochs, thesis.lr_step_epochs) == ("sgd", 0.1, 150, 30)
    cpu = si.train_config(epochs=8, selection="last", optimizer="adam", lr=1e-3, lr_step_epochs=4)
    assert (cpu.max_epochs, cpu.min_epochs, cpu.lr_step_epochs, cpu.selection) == (8, 8, 4, "last")


def test_cap_per_class():
    labels = np.array([0, 0, 0, 1, 1, 2])
    assert list(protocols.cap_per_class(np.arange(6), labels, 2)) == [0, 1, 3, 4, 5]
    assert list(protocols.cap_per_class(np.arange(6), labels, None)) == list(range(6))


def test_fused_utd_mhad_sample_is_skeleton_then_resampled_imu(real_dataset):
    real_dataset("utd_mhad")
    utd = protocols.utd_mhad(per_class=1)
    assert utd.source == "real" and utd.num_classes == 27
    assert len(utd.train) == 27 and len(utd.test) == 27  # one sample per class and split
    skel, iner = utd.samples[0]
    fused = si.utd_mhad_samples(utd.samples[:1], "fused", "dense")[0]
    assert fused.data.shape == (skel.n_frames, 20 * 3 + 6)
    np.testing.assert_allclose(fused.data[:, :60], skel.signals(), rtol=1e-5, atol=1e-6)
    img = si.build_images([fused], "dense", 32, "test")[0]
    assert img.shape == (22, 32, 3) and img.dtype == np.uint8  # 20 joints + 2 IMU triples, 32 columns
    sparse = si.build_images(si.utd_mhad_samples(utd.samples[:2], "fused", "sparse"), "sparse", 32, "t", prereduced=True)
    assert sparse.shape == (2, 32, 32, 3)


def test_synthetic_stand_ins_are_marked_and_shaped():
    b = protocols.etri(per_class=1, scale=0.01)
    assert b.source == "synthetic" and b.num_classes == 55 and all(s.is_synthetic for s in b.samples)
    assert not set(b.train) & set(b.test)
    uav = protocols.uav_human(per_class=1, scale=0.01)
    assert uav.num_classes == 155 and protocols.first_person(uav.samples[0]).data.shape[0] == 1
