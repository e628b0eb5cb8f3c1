"""Chapter 5 experiment shape: specs name thesis cells, run gives result cells, protocols hold."""

import dataclasses

import numpy as np
import pytest

from thesis_lib.data import one_shot as P
from thesis_lib.data import registry, splits
from thesis_lib.experiments import one_shot as dml
from thesis_lib.experiments.selection import one_standard_error_choice
from thesis_lib.experiments.base import Cell
from thesis_lib.thesis.tables import load_tables
from thesis_lib.training.metric_learning import MetricLearningConfig


@pytest.fixture(scope="module")
def thesis():
    return load_tables()


def test_every_spec_names_a_thesis_cell_and_covers_its_own_cells(thesis):
    for table in dml.TABLES:
        t = thesis[table]
        got = {(s.row, s.column) for s in dml.TABLE_SPECS[table]}
        for row, column in got:
            assert t.has_cell(row, column), f"Table {table}: no thesis cell {row!r} / {column!r}"
        own = {(r.name, c) for r in t.rows for c in t.columns
               if r.ours and (not t.ours_columns or c in t.ours_columns)}
        assert own <= got, f"Table {table}: thesis cells without a spec: {sorted(own - got)}"


def test_table_5_3_specs_are_three_modalities_by_six_sizes():
    specs = dml.TABLE_SPECS["5.3"]
    assert len(specs) == 18
    assert {s.column: s.modality for s in specs} == {"Skl.": "skeleton", "Inertial": "inertial", "Fused": "fused"}
    assert sorted({s.n_auxiliary for s in specs}, reverse=True) == list(P.AUXILIARY_SIZES)
    assert all(s.n_auxiliary + s.n_evaluation == 27 and s.kind == "dense" for s in specs)


def test_methods_recipes_and_shared_runs():
    by = {(s.table, s.row, s.column): s for t in dml.TABLES for s in dml.TABLE_SPECS[t]}
    sl = by[("5.7", "SL-DML (ours)", "Accuracy")]
    # SL-DML with 100 auxiliary classes is one run behind Tables 5.1, 5.2 (MS miner, 0.5/0.5), 5.8, 5.10
    for key in [("5.1", "100", "SL-DML (α, β = 0.5)"), ("5.2", "Multi Similarity [Wan+19b], α=0.5, β=0.5", "Accuracy"),
                ("5.8", "100", "SL-DML"), ("5.10", "SL-DML", "Accuracy")]:
        assert by[key].run_key() == sl.run_key(), key
    sk = by[("5.7", "Skeleton-DML (ours)", "Accuracy")]
    assert sk.kind == "skeleton_dml" and sk.run_key() != sl.run_key()
    assert by[("5.2", "Triplet Margin [SKP15], α=1.0, β=0.0", "Accuracy")].run_key() != sl.run_key()
    cfg = dml.spec_config(by[("5.9", "Skeleton-DML (Rot, TM)", "512")],
                          dml.RunSettings(MetricLearningConfig(max_epochs=3)), seed=4)
    assert (cfg.metric_loss, cfg.embedding_size, cfg.alpha, cfg.beta, cfg.seed) == ("triplet_margin", 512, 1.0, 1.0, 4)
    assert cfg.max_epochs == 6  # Table 5.9: twice the epochs (200 vs 100 in the thesis)
    assert dml.spec_config(sl, dml.RunSettings(MetricLearningConfig()), 0).metric_loss == "triplet_margin"
    assert by[("5.10", "TSSI [Yan+19]", "Accuracy")].kind == "tssi"


def _synthetic_utd(tmp_path, per_class=3):
    ds = registry.open_dataset("utd_mhad", tmp_path, allow_synthetic=True, seed=0)
    return dml.cap_per_class(ds, per_class, keep=dml.utd_references(ds))


def test_cap_keeps_every_reference(tmp_path):
    ds = _synthetic_utd(tmp_path)
    assert ds.source == "synthetic" and len(ds) == 27 * 3
    split = dml.split_for(dml.TABLE_SPECS["5.3"][0], ds)
    y, s, t = dml.utd_arrays(ds)
    assert (s[split.references] == 1).all() and (t[split.references] == 1).all()
    assert list(y[split.references]) == list(range(23, 27))


def tiny_trunk():
    """A few-thousand-parameter CNN trunk: the experiment's code path, at test speed."""
    from torch import nn

    return nn.Sequential(nn.Conv2d(3, 8, 3, padding=1), nn.ReLU(), nn.AdaptiveAvgPool2d(1), nn.Flatten())


TINY = MetricLearningConfig(trunk=tiny_trunk, optimizer="adamw", lr=1e-3, max_epochs=1, batch_size=16, num_workers=0,
                            embedding_size=16)


def test_run_gives_result_cells_in_percent_with_the_source(tmp_path):
    ds = _synthetic_utd(tmp_path)
    spec = dml.TABLE_SPECS["5.3"][0]
    res = dml.run(spec, ds, dml.RunSettings(TINY, image_size=16), seeds=(0, 1))
    assert len(res.accuracies) == 2 and all(0.0 <= a <= 1.0 for a in res.accuracies)
    assert res.embeddings.shape == (len(res.split.references) + len(res.split.queries), 16)
    (cell,) = dml.cells({spec: res})
    assert isinstance(cell, Cell)
    assert (cell.table, cell.row, cell.column, cell.kind, cell.unit, cell.source, cell.seeds) == (
        "5.3", "23 train / 4 val", "Skl.", "result", "%", "synthetic", 2)
    assert cell.value == pytest.approx(100 * np.mean(res.accuracies))
    assert "synthetic" in cell.note and "final epoch" in cell.note


def test_inter_modal_run_evaluates_the_other_modality(tmp_path):
    ds = _synthetic_utd(tmp_path, per_class=2)
    spec = [s for s in dml.TABLE_SPECS["5.5"] if s.row == "Skeleton -> Inertial (Dense)"][0]
    res = dml.run(spec, ds, dml.RunSettings(TINY, image_size=16), seeds=(0,))
    assert res.split.inter_modal and res.split.evaluation_modality == "inertial"
    assert res.chance == pytest.approx(1 / 27)


def test_fixed_rule_and_class_draws_differ(tmp_path):
    ds = _synthetic_utd(tmp_path)
    y, s, t = dml.utd_arrays(ds)
    fixed = P.auxiliary_reduction(y, s, t, 7)
    drawn = [P.random_class_split(y, s, t, 7, d) for d in (0, 1)]
    assert fixed.auxiliary_classes == tuple(range(7))
    assert drawn[0].auxiliary_classes != drawn[1].auxiliary_classes != fixed.auxiliary_classes
    spec = [x for x in dml.TABLE_SPECS["5.3"] if x.n_auxiliary == 3 and x.column == "Skl."][0]
    d = dml.class_draws(spec, ds, dml.RunSettings(TINY, image_size=16), draws=(0, 1))
    assert len(d.accuracies) == 2
    row = dml.draw_rows({}, {spec: d})[0]
    assert len(row) == len(dml.DRAW_HEADER)
    assert row[:3] == ["5.3", "3 train / 24 val", "Skl."] and row[3:6] == [None, None, None] and row[11] == 2
    assert row[10] == " / ".join(f"{100 * a:.1f}" for a in d.accuracies)
    fixed = dml.run(spec, ds, dml.RunSettings(TINY, image_size=16), seeds=(0,))
    assert dml.draw_rows({spec: fixed}, {spec: d})[0][3:6] == [round(100 * fixed.mean, 1), 0.0, 1]


def test_class_draws_vary_table_5_4s_six_of_21_wrist_actions_only(tmp_path):
    ds = _synthetic_utd(tmp_path, per_class=1)
    by_row = {s.row: s for s in dml.TABLE_SPECS["5.4"]}
    wrist, thigh = set(range(21)), set(range(21, 27))
    chosen = [s.row for s in dml.TABLE_SPECS["5.4"] + dml.TABLE_SPECS["5.5"] if dml.has_class_choice(s)]
    assert chosen == ["6 train / 6 val, Left wrist", "6 train / 6 val, Left leg"]
    for row, drawn_side in (("6 train / 6 val, Left wrist", "auxiliary"), ("6 train / 6 val, Left leg", "evaluation")):
        spec = by_row[row]
        fixed = dml.split_for(spec, ds)
        splits = [dml.draw_split(spec, ds, d) for d in (0, 1)]
        for sp in splits:
            assert not set(sp.auxiliary_classes) & set(sp.evaluation_classes)
            assert len(sp.auxiliary_classes) == len(sp.evaluation_classes) == 6
            assert set(sp.auxiliary_classes if drawn_side == "auxiliary" else sp.evaluation_classes) <= wrist
            assert set(sp.evaluation_classes if drawn_side == "auxiliary" else sp.auxiliary_classes) == thigh
        side = [getattr(sp, f"{drawn_side}_classes") for sp in [fixed] + splits]
        assert side[0] == tuple(range(6)) and side[1] != side[2] and side[0] not in side[1:]
    with pytest.raises(ValueError, match="no class choice"):
        dml.draw_split(by_row["21 train / 6 val, Left wrist"], ds, 0)
    # the draws part's cells: every Table 5.3 cell and the two 6/6 rows
    assert len(dml.draw_specs(["5.3", "5.4"], ["Skl.", "Inertial", "Fused", "Accuracy"])) == 18 + 2


def test_fused_scaling_changes_only_the_fused_images(tmp_path):
    from thesis_lib.representations.scaling import FUSED_SCALINGS

    ds = _synthetic_utd(tmp_path, per_class=1)
    bank, idx = dml.ImageBank(ds), [0, 1, 2]
    fused = {sc: bank.images("fused", "dense", 16, idx, sc) for sc in FUSED_SCALINGS}
    assert any(not np.array_equal(fused["whole_image"][i], fused["per_modality"][i]) for i in idx)
    # the bank keys fused images by their scaling (no stale hit) and renders the others once
    assert np.array_equal(bank.images("fused", "dense", 16, idx)[0], fused["whole_image"][0])
    skl = [bank.images("skeleton", "dense", 16, idx, sc)[0] for sc in FUSED_SCALINGS]
    assert skl[0] is skl[1]
    # per-modality: each part (IMU first, then the flattened skeleton) is in [0, 1] and spans most of it
    # (the IMU is resampled to the skeleton's length, which may miss an extreme sample)
    sample = dml.modality_sample(ds.records[0], "fused", "per_modality")
    imu_dims = ds.records[0]["inertial"].data.shape[-1]
    for part in (sample.data[:, :imu_dims], sample.data[:, imu_dims:]):
        assert 0.0 <= np.nanmin(part) and np.nanmax(part) <= 1.0 and np.nanmax(part) - np.nanmin(part) > 0.5


def test_fused_scaling_search_scores_every_scaling(tmp_path):
    ds = _synthetic_utd(tmp_path, per_class=3)
    res = dml.fused_scaling_search(ds, dml.RunSettings(TINY, image_size=16), val_classes=3, draws=(0,))
    assert list(res) == ["whole_image", "per_modality"]
    rows = dml.scaling_rows(res)
    assert [r[0] for r in rows] == list(res) and all(0 <= r[1] <= 100 and "/" not in r[3] for r in rows)  # one draw


def test_inertial_scaling_changes_only_the_inertial_images(tmp_path):
    ds = _synthetic_utd(tmp_path, per_class=1)
    bank, idx = dml.ImageBank(ds), [0, 1, 2]
    imu = {sc: bank.images("inertial", "dense", 16, idx, "whole_image", sc) for sc in dml.INERTIAL_SCALINGS}
    assert any(not np.array_equal(imu["whole_image"][i], imu["per_sensor"][i]) for i in idx)
    assert np.array_equal(bank.images("inertial", "dense", 16, idx)[0], imu["whole_image"][0])  # keyed, no stale hit
    skl = [bank.images("skeleton", "dense", 16, idx, "whole_image", sc)[0] for sc in dml.INERTIAL_SCALINGS]
    fused = [bank.images("fused", "dense", 16, idx, "per_modality", sc)[0] for sc in dml.INERTIAL_SCALINGS]
    assert skl[0] is skl[1] and fused[0] is fused[1]  # the other images are rendered once
    sample = dml.modality_sample(ds.records[0], "inertial", inertial_scaling="per_sensor")
    for part in (sample.data[:, :3], sample.data[:, 3:]):  # accelerometer, gyroscope
        assert float(part.min()) == 0.0 and float(part.max()) == pytest.approx(1.0)
    with pytest.raises(ValueError, match="inertial scaling must be one of"):
        dml.modality_sample(ds.records[0], "inertial", inertial_scaling="per_channel")


def test_inertial_scaling_search_holds_out_the_thigh_actions_in_every_draw(tmp_path, monkeypatch):
    ds = _synthetic_utd(tmp_path, per_class=3)
    held = []
    real_fit = dml.fit_spec

    def spy(spec, images, labels, split, config, **kw):
        held.append((tuple(split.evaluation_classes), set(np.asarray(labels)[split.auxiliary])))
        return real_fit(spec, images, labels, split, config, **kw)

    monkeypatch.setattr(dml, "fit_spec", spy)
    base = dml.RunSettings(TINY, image_size=16, modality_image_size={"inertial": 24})
    res = dml.inertial_scaling_search(ds, base, val_classes=4, draws=(0, 1))
    assert list(res) == list(dml.INERTIAL_SCALINGS) == ["whole_image", "per_sensor"]
    assert len(held) == 4 and all(len(r.accuracies) == 2 for r in res.values())
    for evaluated, trained in held:
        assert {21, 22} <= set(evaluated) and len(evaluated) == 4  # actions 22 and 23, and two drawn ones
        assert not trained & set(evaluated) and trained <= set(range(21))  # only wrist actions 1-21 train
    assert held[0] == held[2] and held[1] == held[3]  # the scalings are paired on the same draws
    assert all(r.recipe.image_size == 24 for r in res.values())  # at the inertial runs' size


def test_the_thesis_scaling_stays_unless_per_sensor_leads_by_more_than_one_standard_error():
    def result(accs):
        return dml.SearchResult(dml.Recipe("r"), accs, 0.0, "t", 0.1)

    tie = {"whole_image": result([0.5, 0.6, 0.7]), "per_sensor": result([0.6, 0.5, 0.72])}  # +0.7 +- 5.8 SE
    lead = {"whole_image": result([0.5, 0.6, 0.7]), "per_sensor": result([0.6, 0.7, 0.78])}  # +9.3 +- 0.7 SE
    assert dml.best_inertial_scaling(tie) == "whole_image"
    assert dml.best_inertial_scaling(lead) == "per_sensor"


def test_validation_selection_uses_only_auxiliary_classes(tmp_path):
    ds = _synthetic_utd(tmp_path)
    spec = dml.TABLE_SPECS["5.3"][0]
    cfg = dataclasses.replace(TINY, selection="val")
    res = dml.run(spec, ds, dml.RunSettings(cfg, image_size=16, val_classes=3), seeds=(0,))
    assert "held-out auxiliary" in res.runs[0].selection
    # 3 train classes cannot give up validation classes: the final epoch, said so
    small = [x for x in dml.TABLE_SPECS["5.3"] if x.n_auxiliary == 3][0]
    res3 = dml.run(small, ds, dml.RunSettings(cfg, image_size=16, val_classes=3), seeds=(0,))
    assert res3.selection == "final epoch"


def test_the_cells_selection_says_what_one_shot_compared_and_that_batch_norm_was_recomputed(tmp_path):
    # the table's selection column dropped everything after the first " (": the trunk features and the
    # recomputed batch-norm statistics went unsaid in Tables 5.3-5.5
    ds = _synthetic_utd(tmp_path)
    spec = dml.TABLE_SPECS["5.3"][0]
    cfg = dataclasses.replace(TINY, evaluate_on="trunk", recalibrate_bn=True)
    res = dml.run(spec, ds, dml.RunSettings(cfg, image_size=16), seeds=(0, 1))
    assert res.selection == ("final epoch, batch-norm statistics recomputed on the training images, "
                             "one-shot on the trunk features")
    assert dml.selection_summary("best one-shot accuracy on 4 held-out auxiliary classes (epoch 2 of 3), x") == (
        "best one-shot accuracy on 4 held-out auxiliary classes, x")


def test_a_recipe_refuses_the_loss_fields_that_belong_to_the_spec():
    # spec_config lays the method's loss over a recipe's fields: a recipe's metric_loss was replaced silently
    for field_ in dml.SPEC_LOSS_FIELDS:
        with pytest.raises(ValueError, match=f"recipe 'r'.*{field_}.*belong"):
            dml.Recipe.from_params({"name": "r", field_: 0.5 if field_ in ("alpha", "beta") else "triplet_margin"})
    assert dml.Recipe.from_params({"name": "r", "lr": 0.01}).fields == {"lr": 0.01}


def test_recipe_from_params_and_its_settings():
    r = dml.Recipe.from_params({"name": "r", "trunk": "efficientnet_lite0", "weights_path": "imagenet",
                                "image_size": 48, "epochs": 7, "lr": 0.01, "precision": "bf16-mixed"})
    assert (r.trunk, r.image_size, r.epochs, dict(r.fields)) == ("efficientnet_lite0", 48, 7,
                                                                 {"lr": 0.01, "precision": "bf16-mixed"})
    st = r.settings(dml.RunSettings(MetricLearningConfig(max_epochs=3, batch_size=16), image_size=32, val_classes=4))
    cfg = st.config
    assert (st.image_size, st.val_classes, cfg.max_epochs, cfg.lr, cfg.precision, cfg.batch_size) == (
        48, 4, 7, 0.01, "bf16-mixed", 16)
    assert callable(cfg.trunk) and cfg.normalize is False  # the Lite trunk normalises its own input
    plain = dml.Recipe.from_params({"name": "p"}).settings(dml.RunSettings(TINY))  # no trunk: the base's
    assert (plain.config.trunk, plain.config.normalize, plain.image_size, plain.config.max_epochs) == (
        tiny_trunk, True, 32, 3)


def test_recipe_search_trains_and_scores_only_auxiliary_classes(tmp_path, monkeypatch):
    ds = _synthetic_utd(tmp_path)
    seen = []
    real_fit = dml.fit_spec

    def spy(spec, images, labels, split, config, **kw):
        seen.append(split)
        return real_fit(spec, images, labels, split, config, **kw)

    monkeypatch.setattr(dml, "fit_spec", spy)
    spec = dml.search_spec()
    assert (spec.n_auxiliary, spec.column) == (23, "Skl.")
    recipes = [dml.Recipe("a", image_size=16, epochs=1), dml.Recipe("b", image_size=16, epochs=2)]
    res = dml.recipe_search(spec, ds, dml.RunSettings(TINY, image_size=16), recipes, val_classes=5, draws=(0, 1))
    assert [r.recipe.name for r in res] == ["a", "b"] and all(len(r.accuracies) == 2 for r in res)
    y = np.asarray(ds.labels)
    for split in seen:
        used = np.concatenate([split.auxiliary, split.queries, split.references])
        assert set(y[used]) <= set(range(23)), "an evaluation class of the 23/4 row was used"
        assert len(split.evaluation_classes) == 5 and not set(split.evaluation_classes) & set(split.auxiliary_classes)
    assert seen[0].evaluation_classes != seen[1].evaluation_classes  # two held-out draws
    rows = dml.search_rows(res)
    assert rows[0][:4] == ["a", "tiny_trunk (as built by the factory)", "16px", 1] and rows[0][8] == 20.0  # chance 1/5


def test_image_size_search_scores_each_size_on_the_modalitys_auxiliary_images(tmp_path, monkeypatch):
    ds = _synthetic_utd(tmp_path)
    seen = []
    real_images = dml.ImageBank.images

    def spy(self, modality, kind, size, indices, *scalings):
        seen.append((modality, size, set(np.asarray(ds.labels)[np.asarray(indices)])))
        return real_images(self, modality, kind, size, indices, *scalings)

    monkeypatch.setattr(dml.ImageBank, "images", spy)
    # the base's own inertial size must not leak into the sizes under test
    base = dml.RunSettings(TINY, image_size=16, modality_image_size={"inertial": 40})
    res = dml.image_size_search(ds, base, [8, 16], val_classes=5, draws=(0,))
    assert list(res) == [8, 16] and all(len(r.accuracies) == 1 for r in res.values())
    assert [(m, n) for m, n, _ in seen] == [("inertial", 8), ("inertial", 16)]
    assert all(classes <= set(range(23)) for _, _, classes in seen), "an evaluation class of the 23/4 row was used"
    rows = dml.image_size_rows(res)
    assert [r[0] for r in rows] == [8, 16] and rows[0][4] == 20.0  # chance 1/5


def test_best_image_size_takes_the_highest_mean_then_the_smaller():
    mk = lambda accs: dml.SearchResult(dml.Recipe("r"), accs, 1.0, "t", 0.1)
    assert dml.best_image_size({32: mk([0.5, 0.6]), 64: mk([0.6, 0.7])}) == 64
    assert dml.best_image_size({64: mk([0.6]), 32: mk([0.6])}) == 32


def test_a_run_trains_at_its_training_modalitys_image_size():
    settings = dml.RunSettings(TINY, image_size=32, modality_image_size={"inertial": 64})
    by = {(s.modality, s.evaluation_modality): s for s in dml.TABLE_SPECS["5.5"]}
    skl = next(s for s in dml.TABLE_SPECS["5.3"] if s.modality == "skeleton")
    imu = next(s for s in dml.TABLE_SPECS["5.4"])
    assert dml.spec_config(skl, settings, 0).image_size == 32
    assert dml.spec_config(imu, settings, 0).image_size == 64
    assert dml.spec_config(by[("inertial", "skeleton")], settings, 0).image_size == 64
    assert dml.spec_config(by[("skeleton", "inertial")], settings, 0).image_size == 32
    assert dml.RunSettings(TINY, image_size=32).image_size_for("inertial") == 32


def test_epochs_by_auxiliary_takes_the_smallest_measured_size_at_or_above():
    base = dataclasses.replace(TINY, max_epochs=10)
    st = dml.RunSettings(base, epochs_by_auxiliary={"skeleton": {3: 1, 7: 2, 11: 10}, "inertial": {7: 3}})
    assert [st.epochs_for("skeleton", n) for n in (1, 3, 4, 7, 8, 11, 15, 23)] == [1, 1, 2, 2, 10, 10, 10, 10]
    assert st.epochs_for("skeleton", None) == 10  # every class (Table 5.5): the base's
    assert [st.epochs_for("inertial", n) for n in (6, 7, 8)] == [3, 3, 10]
    assert st.epochs_for("fused", 3) == 10 and dml.RunSettings(base).epochs_for("skeleton", 3) == 10
    # the spec's modality and auxiliary size decide its run; Table 5.4's 6-class rows follow the 7
    by = {(s.table, s.row, s.column): s for t in ("5.3", "5.4") for s in dml.TABLE_SPECS[t]}
    assert dml.spec_config(by[("5.3", "3 train / 24 val", "Skl.")], st, 0).max_epochs == 1
    assert dml.spec_config(by[("5.3", "7 train / 20 val", "Skl.")], st, 0).max_epochs == 2
    assert dml.spec_config(by[("5.3", "19 train / 8 val", "Skl.")], st, 0).max_epochs == 10
    assert dml.spec_config(by[("5.3", "3 train / 24 val", "Fused")], st, 0).max_epochs == 10
    assert dml.spec_config(by[("5.4", "6 train / 21 val, Left leg", "Accuracy")], st, 0).max_epochs == 3
    # the thesis's doubled epochs of Table 5.9 apply on top
    doubled = dataclasses.replace(by[("5.3", "3 train / 24 val", "Skl.")], table="5.9")
    assert dml.spec_config(doubled, st, 0).max_epochs == 2


def test_epochs_search_trains_k_auxiliary_classes_and_scores_the_rest(tmp_path, monkeypatch):
    ds = _synthetic_utd(tmp_path)
    seen = []
    real_fit = dml.fit_spec

    def spy(spec, images, labels, split, config, **kw):
        seen.append((spec.modality, split, config.max_epochs))
        return real_fit(spec, images, labels, split, config, **kw)

    monkeypatch.setattr(dml, "fit_spec", spy)
    # the base's own rule must not leak into the epochs under test
    base = dml.RunSettings(TINY, image_size=16, epochs_by_auxiliary={"skeleton": {23: 5}, "inertial": {23: 5}})
    res = dml.epochs_search(ds, base, [20, 18], [2, 1], modalities=["skeleton", "inertial"], draws=(0, 1))
    assert list(res) == [("skeleton", 20), ("skeleton", 18), ("inertial", 20), ("inertial", 18)]
    assert all(list(by) == [1, 2] and all(len(r.accuracies) == 2 for r in by.values()) for by in res.values())
    assert [(m, len(sp.auxiliary_classes), len(sp.evaluation_classes), e) for m, sp, e in seen[:4]] == [
        ("skeleton", 20, 3, 1), ("skeleton", 20, 3, 1), ("skeleton", 20, 3, 2), ("skeleton", 20, 3, 2)]
    y = np.asarray(ds.labels)
    for _, sp, _ in seen:
        used = np.concatenate([sp.auxiliary, sp.queries, sp.references])
        assert set(y[used]) <= set(range(23)), "an evaluation class of the 23/4 row was used"
        assert not set(sp.evaluation_classes) & set(sp.auxiliary_classes)
    rows = dml.epochs_rows(res)
    assert len(rows) == 8 and rows[0][:4] == ["skeleton", 20, 3, 1]
    assert all(sum(r[7] == "yes" for r in rows if r[:2] == [m, k]) == 1 for m, k in res)
    assert set(dml.epochs_rule(res)) == {"skeleton", "inertial"}
    with pytest.raises(ValueError, match="training sizes"):
        dml.epochs_search(ds, base, [22], [1])


def test_best_epochs_takes_the_fewest_within_one_paired_standard_error():
    mk = lambda accs: dml.SearchResult(dml.Recipe("r"), accs, 1.0, "t", 0.1)
    # 1 epoch ahead on every draw; then 10 epochs ahead by more than the noise; then a tie within it
    assert dml.best_epochs({10: mk([0.40, 0.42, 0.45]), 1: mk([0.48, 0.47, 0.50])}) == 1
    assert dml.best_epochs({1: mk([0.50, 0.52, 0.55]), 10: mk([0.58, 0.57, 0.60])}) == 10
    assert dml.best_epochs({1: mk([0.55, 0.50, 0.60]), 3: mk([0.56, 0.52, 0.58]), 10: mk([0.50, 0.60, 0.61])}) == 1
    res = {("skeleton", 3): {1: mk([0.5, 0.6]), 10: mk([0.3, 0.4])}, ("inertial", 3): {1: mk([0.2]), 10: mk([0.6])}}
    assert dml.epochs_rule(res) == {"skeleton": {3: 1}, "inertial": {3: 10}}


def test_best_recipe_takes_the_first_listed_within_one_paired_standard_error():
    mk = lambda name, accs, sec: dml.SearchResult(dml.Recipe(name, image_size=16, epochs=1), accs, sec, "t", 0.2)
    # one draw: no standard error, so only the best (or an exact tie, listed first) qualifies
    assert dml.best_recipe([mk("a", [0.5], 1), mk("b", [0.7], 9), mk("c", [0.6], 1)]).recipe.name == "b"
    assert dml.best_recipe([mk("first", [0.7], 9), mk("second", [0.7], 2)]).recipe.name == "first"
    # paired gaps of 0.02 +- 0.03 SE: the cheaper, first-listed recipe stands; a steady lead of 0.05 wins
    noisy = [mk("cheap", [0.60, 0.70, 0.65], 1), mk("costly", [0.67, 0.66, 0.68], 9)]
    assert dml.best_recipe(noisy).recipe.name == "cheap"
    steady = [mk("cheap", [0.60, 0.70, 0.65], 1), mk("costly", [0.65, 0.75, 0.70], 9)]
    assert dml.best_recipe(steady).recipe.name == "costly"
    assert dml.best_image_size({64: mk("64", [0.62, 0.69, 0.66], 2), 32: mk("32", [0.60, 0.70, 0.65], 1)}) == 32


def test_ntu_protocol_sizes_are_exact_from_the_statistics(real_dataset):
    from thesis_lib.data.ntu_statistics import load_statistics

    root = real_dataset("ntu_rgbd").parent
    rows = dml.ntu_protocol_rows(load_statistics("ntu120", root), sizes=(100, 20))
    assert rows[0][0] == 100 and rows[0][3] == 20
    assert rows[0][1] > rows[1][1] and rows[0][2] == rows[1][2]  # same evaluation set for every K


def test_ntu_split_on_the_stand_in(tmp_path):
    ds = registry.open_dataset("ntu120", tmp_path, allow_synthetic=True, scale=0.01, seed=0)
    split = dml.ntu_split(ds, 40)
    assert split.evaluation_classes == tuple(a - 1 for a in splits.NTU120_ONE_SHOT_ACTIONS)
    assert len(split.auxiliary_classes) == 40 and not set(split.auxiliary_classes) & set(split.evaluation_classes)
    assert len(split.references) == 20 and "first sample" in split.info["reference"]


def test_table_5_6_is_not_regenerated_without_real_simitate(tmp_path):
    sim = registry.open_dataset("simitate", tmp_path, allow_synthetic=True, seed=0)
    rows = dml.not_regenerated_rows(dml.TABLE_SPECS["5.6"], sim)
    assert len(rows) == 7 and all("not regenerated" in r[3] for r in rows)
    with pytest.raises(ValueError, match="not regenerated"):
        dml.run(dml.TABLE_SPECS["5.6"][0], sim, dml.RunSettings(TINY))


def test_simitate_protocol_on_class_metadata():
    names = ["circle", "zickzack", "mix", "close", "bring"] + [f"c{i}" for i in range(21)]
    y = np.repeat(np.arange(26), 3)
    seq = np.array([f"{c}_{k}" for c in range(26) for k in (2, 0, 1)])
    s = dml.simitate_split(y, seq, names, 22, 4)
    assert s.evaluation_classes == (1, 2, 3, 4) and len(s.auxiliary_classes) == 22
    assert list(seq[s.references]) == [f"{c}_0" for c in (1, 2, 3, 4)]  # first by name
    s8 = dml.simitate_split(y, seq, names, 18, 8)
    assert len(s8.evaluation_classes) == 8 and set(s8.evaluation_classes[4:]) == {22, 23, 24, 25}
    with pytest.raises(ValueError):
        dml.simitate_split(y, seq, names, 22, 8)


def test_auxiliary_curves_and_figure():
    spec = dml.TABLE_SPECS["5.3"]
    fake = {s: dml.SpecResult(s, [0.5, 0.7], [], None, "real", "final epoch", 1.0) for s in spec}
    curves = dml.auxiliary_curves(fake, "5.3")
    assert set(curves) == {"Skl.", "Inertial", "Fused"} and [k for k, _, _ in curves["Skl."]] == [3, 7, 11, 15, 19, 23]
    assert curves["Skl."][0][1] == pytest.approx(60.0)
    fig = dml.auxiliary_figure(curves, "t", thesis=dml.thesis_curves(load_tables()["5.3"], list(curves)))
    assert len(fig.axes[0].lines) >= 3


@pytest.mark.slow
def test_umap_figure_marks_references():
    # umap-learn compiles on first import (~30 s): kept out of the fast path by the slow mark
    from thesis_lib.figures.embedding import umap_figure

    rng = np.random.default_rng(0)
    emb = np.concatenate([rng.normal(c, 0.1, size=(10, 8)) for c in range(3)])
    fig = umap_figure(emb, np.repeat([0, 1, 2], 10), ["a", "b", "c"], references=[0, 10, 20], seed=0)
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert labels[:3] == ["a", "b", "c"] and "reference" in labels[-1]


TRAINING_PARTS = ("utd", "draws", "transfer", "ntu")  # the default's parts after the search
CARRYING_PARTS = ("modality",) + TRAINING_PARTS  # the parts that train with the search's choice


def test_default_parts_train_with_the_recipe_and_scaling_the_committed_search_chose(committed_table):
    # The default runs the search in its own part and writes its choice into the parameters, so
    # the other parts need not repeat it: this fails when the search's record and the parameters part.
    from thesis_lib import params as PR

    parts = PR.load_parts("04_one_shot_dml", "default")
    rows = committed_table("5_recipe_search")
    # best_recipe's rule on the committed per-draw accuracies: the first listed within one paired SE of the best
    per_draw = [[float(a) for a in r["per draw"].split(" / ")] for r in rows]
    best = rows[one_standard_error_choice(per_draw)]
    searched = {r["name"]: dml.Recipe.from_params(r) for r in parts["search"]["recipes"]}
    assert set(searched) == {r["recipe"] for r in rows}
    recipe = searched[best["recipe"]]
    for name in CARRYING_PARTS:
        p = parts[name]
        assert p["recipes"] == [], name
        assert (p["trunk"], p["weights_path"]) == ((recipe.trunk, recipe.weights_path) if recipe.trunk
                                                   else (p["trunk"], p["weights_path"])), name
        assert (p["image_size"], p["epochs"]) == (recipe.image_size, recipe.epochs), name
        assert all(p[k] == v for k, v in recipe.fields.items()), name
    # the fused column follows the committed fused-scaling measurement (highest validation accuracy)
    scaling = max(committed_table("5_fused_scaling"), key=lambda r: float(r["validation accuracy"]))["scaling"]
    assert all(parts[name]["fused_scaling"] == scaling for name in ("search",) + CARRYING_PARTS)
    # the inertial images follow the committed inertial-scaling measurement (best_inertial_scaling's rule:
    # the thesis's whole_image unless per_sensor leads by more than one paired SE), in every part
    per_draw = {r["scaling"]: [float(a) for a in r["per draw"].split(" / ")] for r in committed_table("5_inertial_scaling")}
    assert list(per_draw) == list(dml.INERTIAL_SCALINGS)
    chosen = list(per_draw)[one_standard_error_choice(list(per_draw.values()))]
    assert all(p["inertial_scaling"] == chosen for p in parts.values())
    # the inertial runs' image size follows the committed size measurement (highest mean, tie: smaller)
    sizes = committed_table("5_inertial_image_size")
    sizes = sorted(sizes, key=lambda r: int(r["image size (px)"]))  # smallest first, as best_image_size
    size = sizes[one_standard_error_choice([[float(a) for a in r["per draw"].split(" / ")] for r in sizes])]["image size (px)"]
    assert [int(r["image size (px)"]) for r in sizes] == sorted(parts["modality"]["inertial_search_sizes"])
    assert all(parts[name]["modality_image_size"].get("inertial", parts[name]["image_size"]) == int(size)
               for name in CARRYING_PARTS + ("epochs",))
    # the epochs part measures what the training parts train: the same images, sizes and representation
    for k in ("image_size", "modality_image_size", "evaluate_on", "fused_scaling", "inertial_scaling", "trunk"):
        assert all(parts["epochs"][k] == parts[name][k] for name in TRAINING_PARTS), k
    # the epochs by auxiliary-set size follow the committed epochs table (best_epochs' rule per modality and size)
    by: dict = {}
    for r in committed_table("5_epochs_by_size"):
        by.setdefault((r["modality"], int(r["training classes"])), {})[int(r["epochs"])] = [
            float(a) for a in r["per draw"].split(" / ")]
    epochs = parts["epochs"]
    assert sorted(by) == sorted((m, k) for m in epochs["epochs_search_modalities"] for k in epochs["epochs_search_sizes"])
    assert all(sorted(v) == sorted(epochs["epochs_search_candidates"]) for v in by.values())
    rule: dict = {}
    for (m, k), runs in by.items():
        order = sorted(runs)  # fewest first, as best_epochs
        rule.setdefault(m, {})[k] = order[one_standard_error_choice([runs[e] for e in order])]
    assert all(parts[name]["epochs_by_auxiliary"] == rule for name in TRAINING_PARTS), rule
    assert epochs["epochs"] == parts["utd"]["epochs"] and epochs["epochs_by_auxiliary"] == {}
    # the training parts cover the profile's tables once; the search parts train none, and the
    # modality tables run in their own part only
    whole = PR.load_params("04_one_shot_dml", "default")["tables"]
    assert set(parts) == {"search", "modality", "epochs"} | set(TRAINING_PARTS)
    assert parts["search"]["tables"] == parts["modality"]["tables"] == parts["epochs"]["tables"] == []
    assert [name for name, p in parts.items() if p["modality_search"]] == ["modality"]
    assert sorted(t for name in TRAINING_PARTS for t in parts[name]["tables"]) == sorted(whole)


def test_the_readout_table_averages_each_readout_over_seeds_and_marks_the_cells(tmp_path, monkeypatch):
    ds = _synthetic_utd(tmp_path)
    spec = dml.TABLE_SPECS["5.3"][0]
    cfg = dataclasses.replace(TINY, evaluate_on="trunk", report_on=("embedding",))
    res = dml.run(spec, ds, dml.RunSettings(cfg, image_size=16), seeds=(0, 1))
    assert [r.readouts["trunk"] for r in res.runs] == res.accuracies  # the cell's read-out is the cell
    by_layer = res.readouts
    assert list(by_layer) == ["trunk", "embedding"] and all(len(v) == 2 for v in by_layer.values())
    layers = dml.readout_layers({spec: res})
    header = dml.readout_header(layers, "trunk")
    assert header[4:6] == ("trunk (the cell)", "embedding")
    (row,) = dml.readout_rows({spec: res}, load_tables(), layers)
    assert len(row) == len(header) and row[:3] == [spec.table, spec.row, spec.column]
    assert row[3] == 92.7  # the printed cell, beside
    assert row[4] == round(100 * np.mean(res.accuracies), 1)
    assert row[5] == round(100 * np.mean(by_layer["embedding"]), 1) and row[-2:] == [2, "synthetic"]
    # the searches and the class draws score the compared read-out alone (the others are for the tables)
    seen, fit = [], dml.fit_spec
    monkeypatch.setattr(dml, "fit_spec", lambda *a, **k: seen.append(a[4].report_on) or fit(*a, **k))
    dml.recipe_search(spec, ds, dml.RunSettings(cfg, image_size=16), [dml.Recipe("r", image_size=16, epochs=1)],
                      val_classes=3)
    assert seen == [()]
    draws = dml.class_draws(spec, ds, dml.RunSettings(cfg, image_size=16), [0])
    assert list(draws.runs[0].readouts) == ["trunk"]
