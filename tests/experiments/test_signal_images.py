import numpy as np
import pytest

from thesis_lib.data import registry
from thesis_lib.experiments import signal_images as si
from thesis_lib.thesis.tables import load_tables


def test_every_row_name_is_a_thesis_row():
    tables = load_tables()
    for table, specs in si.TABLE_ROWS.items():
        assert {s.row for s in specs} <= set(tables[table].row_names), table
        for part in si.parts_of(table):
            for column in si.part_columns(part):
                assert column in tables[table].columns, (part, column)
    assert len(si.UTD_MHAD_ROWS) == 12 and len({s.row for s in si.UTD_MHAD_ROWS}) == 12
    for (row, column), (part, src_row) in si.SUMMARY_3_11.items():
        assert tables["3.11"].has_cell(row, column)
        assert src_row in {s.row for s in si.TABLE_ROWS[part.split("/")[0]]}


def test_every_table_part_names_a_registered_protocol():
    for part, (dataset, protocol, _) in si.TABLE_PARTS.items():
        assert protocol in registry.spec(dataset).protocols, part
    assert si.parts_of("3.3") == ["3.3/CS", "3.3/CV"] and si.parts_of("3.4") == ["3.4"]


def test_thesis_config_and_cpu_scaling():
    thesis = si.train_config(epochs=None, selection="val")
    assert (thesis.optimizer, thesis.lr, thesis.min_epochs, thesis.lr_step_epochs) == ("sgd", 0.1, 150, 30)
    cpu = si.train_config(epochs=8, selection="last", optimizer="adam", lr=1e-3, lr_step_epochs=4)
    assert (cpu.max_epochs, cpu.min_epochs, cpu.lr_step_epochs, cpu.selection) == (8, 8, 4, "last")


def test_cap_per_class():
    labels = np.array([0, 0, 0, 1, 1, 2])
    assert list(si.cap_per_class(np.arange(6), labels, 2)) == [0, 1, 3, 4, 5]
    assert list(si.cap_per_class(np.arange(6), labels, None)) == list(range(6))


def test_prepare_real_utd_mhad_and_fused_sample(real_dataset):
    real_dataset("utd_mhad")
    ds = registry.open_dataset("utd_mhad")
    utd = si.prepare(ds, "cross_subject", per_class=1)
    assert utd.source == "real" and utd.num_classes == 27 and utd.protocol == "utd_mhad_cross_subject"
    assert len(utd.train) == 27 and len(utd.test) == 27  # one sample per class and split
    assert {r.subject for r in utd.records[:27]} <= {1, 3, 5, 7} and {r.subject for r in utd.records[27:]} <= {2, 4, 6, 8}
    spec = si.SignalImageRow("3.4", "x", "dense", "fused")
    (fused,), prereduced = si.row_samples(utd.records[:1], spec)
    skel = utd.records[0]["skeleton"]
    assert not prereduced and fused.data.shape == (skel.n_frames, 20 * 3 + 6)
    np.testing.assert_allclose(fused.data[:, :60], skel.signals(), rtol=1e-5, atol=1e-6)
    img = si.build_images([fused], "dense", 32, "test")[0]
    assert img.shape == (22, 32, 3) and img.dtype == np.uint8  # 20 joints + 2 IMU triples, 32 columns
    samples, prereduced = si.row_samples(utd.records[:2], si.SignalImageRow("3.4", "x", "sparse", "fused"))
    assert prereduced and si.build_images(samples, "sparse", 32, "t", prereduced=True).shape == (2, 32, 32, 3)


def test_cells_are_results_in_percent():
    run = type("Run", (), {"selection": "last"})()
    res = si.RowResult("Ours (Dense, Skeleton)", {"accuracy": 0.5, "mpcA": 0.25}, {"accuracy": 0.1, "mpcA": 0.0},
                       [run, run])
    (cell,) = si.cells({"Ours (Dense, Skeleton)": res}, "3.4", {"Accuracy": "accuracy"}, "real")
    assert (cell.kind, cell.unit, cell.value, cell.std, cell.seeds) == ("result", "%", 50.0, 10.0, 2)
    summary = si.summary_3_11({"3.4": {"Ours (Dense, Skeleton)": res}}, {"3.4": "real"})
    assert [(c.row, c.column, c.value) for c in summary] == [("Ours (Dense)", "UTD-MHAD Skl", 50.0)]


def test_synthetic_stand_ins_are_marked_and_shaped():
    etri = si.prepare(registry.open_dataset("etri_activity3d", allow_synthetic=True, scale=0.01), "cross_subject",
                      per_class=1)
    assert etri.source == "synthetic" and etri.num_classes == 55 and all(r.is_synthetic for r in etri.records)
    assert not set(etri.train) & set(etri.test) and "not under the data root" in etri.note
    uav = si.prepare(registry.open_dataset("uav_human", allow_synthetic=True, scale=0.01), "csv1", per_class=1)
    (one,), _ = si.row_samples(uav.records[:1], si.SignalImageRow("3.9", "x", "dense", persons=1))
    assert uav.num_classes == 155 and one.data.shape[0] == 1 and uav.records[0]["skeleton"].data.shape[0] == 2


def test_no_stand_in_unless_allowed(tmp_path):
    with pytest.raises(registry.MissingDatasetError, match="etri_activity3d"):
        registry.open_dataset("etri_activity3d", data_root=tmp_path)
    with pytest.raises(registry.MissingDatasetError, match="require_real"):
        registry.open_dataset("utd_mhad", data_root=tmp_path, require_real=True, allow_synthetic=True)


def test_the_params_schema_names_the_folder_each_table_reads():
    from thesis_lib.params import CnnActionRecognition

    for table, folder in CnnActionRecognition.TABLE_FOLDERS.items():
        assert registry.spec(si.TABLE_PARTS[si.parts_of(table)[0]][0]).folder == folder, table
    assert set(CnnActionRecognition.TABLE_FOLDERS) == {p.split("/")[0] for p in si.TABLE_PARTS} - {"3.4"}
    needs = CnnActionRecognition.needs({"tables": ["3.5"], "basic_motions": True})
    assert needs == ("utd_mhad", "aril", "basic_motions")


def test_headline_rows_are_those_table_3_11_repeats():
    assert si.headline_rows("3.4") == ["Ours (Sparse, Skeleton, AIS)", "Ours (Sparse, Inertial, AIS)",
                                       "Ours (Sparse, Fused, AIS)", "Ours (Dense, Skeleton)",
                                       "Ours (Dense, Inertial)", "Ours (Dense, Fused)"]


def test_recipe_from_params_overrides_the_base_config():
    base = si.train_config(epochs=8, selection="last", optimizer="adamw", lr=1e-3, schedule="onecycle")
    r = si.Recipe.from_params({"name": "x", "image_size": 48, "epochs": 20, "arch": "efficientnet_lite0",
                               "weights_path": "imagenet"})
    cfg = r.config(base)
    assert (cfg.max_epochs, cfg.arch, cfg.weights_path, cfg.schedule, r.image_size) == (
        20, "efficientnet_lite0", "imagenet", "onecycle", 48)


def test_fused_rows_scale_each_modality_where_asked_and_cache_under_another_key(real_dataset):
    real_dataset("utd_mhad")
    utd = si.prepare(registry.open_dataset("utd_mhad"), "cross_subject", per_class=1)
    spec = si.SignalImageRow("3.4", "x", "dense", "fused")
    (whole,), _ = si.row_samples(utd.records[:1], spec)
    (per,), _ = si.row_samples(utd.records[:1], spec, "per_modality")
    skel = per.data[:, :60]
    assert (skel.min(), skel.max()) == (0.0, pytest.approx(1.0)) and np.ptp(whole.data[:, :60]) < 0.05 * np.ptp(whole.data)
    assert si._cache_id(utd, spec, "per_modality") != si._cache_id(utd, spec)  # else the cache serves the other images
    skl = si.SignalImageRow("3.4", "x", "dense", "skeleton")
    assert si._cache_id(utd, skl, "per_modality") == si._cache_id(utd, skl)  # only fused rows change
    (same,), _ = si.row_samples(utd.records[:1], skl, "per_modality")
    np.testing.assert_array_equal(same.data, utd.records[0]["skeleton"].data)


def test_select_rows_keeps_the_table_order_and_refuses_an_unknown_row():
    assert si.select_rows("3.4", None) == list(si.TABLE_ROWS["3.4"])
    picked = si.select_rows("3.4", ["Ours (Dense, Fused)", "Ours (Sparse, Fused)"])
    assert [s.row for s in picked] == ["Ours (Sparse, Fused)", "Ours (Dense, Fused)"]
    assert si.select_rows("3.4", []) == []
    with pytest.raises(ValueError, match="no row"):
        si.select_rows("3.4", ["Ours (Dense, Fusd)"])


# The (representation, modality) images the default trains at 128 px instead of the search's size,
# each measured ahead on held-out training subjects with the chosen recipe
# (scripts/probe_signal_recipe.py --image-size 128, four folds; the sparse inertial and fused rows
# two folds each; its docstring and params/default/02_cnn_action_recognition.yaml have the numbers):
# a size changed without such a measurement fails the test below, however the parts are split.
AT_128 = {("sparse", "skeleton"), ("sparse", "inertial"), ("sparse", "fused"), ("dense", "inertial")}


def _measured_sizes(rows, search_size):
    """A part's ``image_size`` as the measurements prescribe for its rows: 128 px for a representation
    whose rows are all in AT_128, the search's size otherwise (also for representations it trains none of)."""
    specs = si.select_rows("3.4", rows)
    sizes = {}
    for rep in ("sparse", "dense"):
        measured = {(s.representation, s.modality) in AT_128 for s in specs if s.representation == rep}
        assert len(measured) <= 1, f"{rep} rows measured and unmeasured at 128 px share one part: {rows}"
        sizes[rep] = 128 if measured == {True} else search_size
    return sizes


# The rows the default trains 80 epochs instead of the search's 40, each measured ahead on held-out
# training subjects (scripts/probe_signal_recipe.py --epochs 80, four folds: dense skeleton + AIS
# +2.8 +- 1.6 SE, sparse skeleton + AIS at 128 px +3.3 +- 2.4 SE against 40 epochs), keyed by
# (representation, modality, AIS) like AT_128.
AT_80_EPOCHS = {("dense", "skeleton", True), ("sparse", "skeleton", True)}


# The rows the default trains with ImageNet Lite2 instead of the search's trunk, measured ahead on
# held-out training subjects (probe_signal_recipe.py --set arch=efficientnet_lite2, four folds: dense
# skeleton +2.5 +- 2.5 SE; with AIS at 80 epochs two folds, +7.5 / +0.9), keyed like AT_80_EPOCHS.
WITH_LITE2 = {("dense", "skeleton", False), ("dense", "skeleton", True)}


def _measured_arch(rows, search_arch):
    """A part's ``arch``: efficientnet_lite2 when all its rows are in WITH_LITE2, the search's otherwise."""
    measured = {(s.representation, s.modality, s.ais) in WITH_LITE2 for s in si.select_rows("3.4", rows)}
    assert len(measured) <= 1, f"rows measured and unmeasured with Lite2 share one part: {rows}"
    return "efficientnet_lite2" if measured == {True} else search_arch


def _measured_epochs(rows, search_epochs):
    """A part's ``epochs``: 80 when all its rows are in AT_80_EPOCHS, the search's otherwise."""
    measured = {(s.representation, s.modality, s.ais) in AT_80_EPOCHS for s in si.select_rows("3.4", rows)}
    assert len(measured) <= 1, f"rows measured and unmeasured at 80 epochs share one part: {rows}"
    return 80 if measured == {True} else search_epochs


def test_measured_exceptions_are_per_row_and_refuse_a_mixed_part():
    assert _measured_epochs(["Ours (Dense, Skeleton, AIS)"], 40) == 80
    assert _measured_epochs(["Ours (Sparse, Skeleton, AIS)"], 40) == 80
    assert _measured_epochs(["Ours (Sparse, Inertial, AIS)"], 40) == 40
    assert _measured_sizes(["Ours (Dense, Inertial)"], 64) == {"sparse": 64, "dense": 128}
    with pytest.raises(AssertionError, match="80 epochs"):
        _measured_epochs(["Ours (Dense, Skeleton)", "Ours (Dense, Skeleton, AIS)"], 40)
    assert _measured_arch(["Ours (Dense, Skeleton)"], "efficientnet_lite0") == "efficientnet_lite2"
    assert _measured_arch(["Ours (Sparse, Skeleton, AIS)"], "efficientnet_lite0") == "efficientnet_lite0"
    with pytest.raises(AssertionError, match="Lite2"):
        _measured_arch(["Ours (Dense, Skeleton)", "Ours (Dense, Inertial)"], "efficientnet_lite0")
    with pytest.raises(AssertionError, match="128 px"):
        _measured_sizes(["Ours (Dense, Skeleton)", "Ours (Dense, Inertial)"], 64)


def test_default_parts_train_with_the_recipe_and_scaling_the_committed_search_chose(committed_table):
    # The default runs the recipe search and the fused-scaling ablation in part `search` and writes
    # their choice into the training parts' parameters: this fails when the record and those part.
    from thesis_lib import params as PR

    parts = PR.load_parts("02_cnn_action_recognition", "default")
    search = committed_table("3.4_recipe_search")
    best = max(search, key=lambda r: float(r["validation accuracy"]))  # the notebook's rule: the first best
    candidates = {r["name"]: si.Recipe.from_params(r) for r in parts["search"]["recipes"]}
    assert set(candidates) == {r["recipe"] for r in search}
    recipe = candidates[best["recipe"]]
    scaling = max(committed_table("3.4_fused_scaling"), key=lambda r: float(r["validation accuracy"]))["scaling"]
    training = [name for name in parts if name != "search"]
    for name in training:
        p = parts[name]
        assert p["recipes"] == [] and p["fused_ablation_seeds"] == [] and not p["basic_motions"], name
        expected = (_measured_epochs(p["rows"], recipe.epochs), _measured_sizes(p["rows"], recipe.image_size))
        assert (p["epochs"], p["image_size"]) == expected, name
        assert p["arch"] == _measured_arch(p["rows"], recipe.fields["arch"]), name
        assert all(p[k] == v for k, v in recipe.fields.items() if k != "arch"), name
        assert p["fused_scaling"] == scaling, name
    # the training parts cover Table 3.4's 12 rows; the search part trains none of them
    rows = {r for name in training for r in parts[name]["rows"]}
    assert parts["search"]["rows"] == [] and sorted(rows) == sorted(s.row for s in si.TABLE_ROWS["3.4"])
    # a row in several parts is split by seed (the seeds each part runs it on, as notebook 02 picks
    # them, disjoint and together the base's), so that compare pools the cells into one
    # (thesis_lib/thesis/shards.py)
    from thesis_lib.thesis.shards import cell_seeds

    base_seeds = PR.load_params("02_cnn_action_recognition", "default")["seeds"]
    headline = si.headline_rows("3.4")

    def row_seeds(p, row):
        reduced = p["non_headline_seeds"] is not None and row not in headline
        return p["non_headline_seeds"] if reduced else p["seeds"]

    # every row of Table 3.4 over the base's seeds: the six headline rows in their parts, the other
    # six (1 seed in their own part, `non_headline_seeds`) with parts that add the other seeds
    split = 0
    for row in rows:
        owners = [name for name in training if row in parts[name]["rows"]]
        seeds = [s for name in owners for s in row_seeds(parts[name], row)]
        assert sorted(seeds) == sorted(base_seeds), (row, owners, seeds)
        if len(owners) > 1:
            split += 1
            for name in owners:  # compare's rule gives the seeds the notebook runs the row on
                recorded = {k: None if parts[name][k] is None else tuple(parts[name][k])
                            for k in ("seeds", "non_headline_seeds")}
                assert cell_seeds("3.4", row, recorded) == tuple(row_seeds(parts[name], row)), (name, row)
    assert split >= 6, split
