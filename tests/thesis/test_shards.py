"""thesis_lib.thesis.shards: one row trained in several parts, each on its own seeds, pooled."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

from thesis_lib.experiments.base import Cell
from thesis_lib.outputs import Outputs
from thesis_lib.thesis import findings as F
from thesis_lib.thesis.compare import compare, read_regenerated
from thesis_lib.thesis.shards import pool_seed_shards, pooled_mean_std
from thesis_lib.thesis.tables import load_tables

PROFILE = "smoke"
ROW = "Ours (Sparse, Skeleton, AIS)"


def _part(base, name, values, seeds, recorded=True, row=ROW, non_headline_seeds=None):
    """A part's regenerated cell over ``values`` (one per seed, as a notebook writes it: mean,
    sample std, count) and its executed notebook recording ``seeds`` (and ``non_headline_seeds``)."""
    out = Outputs(name, PROFILE, base=base)
    std = float(np.std(values, ddof=1)) if len(values) > 1 else 0.0
    out.cells([Cell("3.4", row, "Accuracy", float(np.mean(values)), "result", "%", "real", std=std,
                    seeds=len(values))])
    nb = base / PROFILE / "notebooks"
    nb.mkdir(parents=True, exist_ok=True)
    parameters = {"seeds": list(seeds), "non_headline_seeds": non_headline_seeds}
    meta = {"thesis_lib": {"parameters": parameters}} if recorded else {}
    (nb / f"{name}.ipynb").write_text(json.dumps({"metadata": meta, "cells": []}))


def _row(base, row=ROW):
    with open(base / PROFILE / "tables" / "table_3.4.csv", newline="") as f:
        return [r for r in csv.DictReader(f) if r["row"] == row]


@pytest.mark.parametrize("groups", [[[90.0], [86.0], [85.5]], [[90.0, 88.0], [86.0]], [[1.0, 2.0, 4.0], [8.0, 16.0]]])
def test_pooled_mean_and_std_equal_those_of_the_union(groups):
    parts = [(len(g), float(np.mean(g)), float(np.std(g, ddof=1)) if len(g) > 1 else 0.0) for g in groups]
    union = [v for g in groups for v in g]
    mean, std = pooled_mean_std(parts)
    assert mean == pytest.approx(np.mean(union)) and std == pytest.approx(np.std(union, ddof=1))
    assert pooled_mean_std([(1, 5.0, None)]) == (5.0, 0.0)
    with pytest.raises(ValueError, match="at least one"):
        pooled_mean_std([(0, 5.0, None), (1, 2.0, None)])


def test_three_one_seed_parts_pool_into_one_cell_over_three_seeds(tmp_path):
    for seed, value in enumerate([90.0, 86.0, 85.5]):
        _part(tmp_path, f"02_test.shard-s{seed}", [value], [seed])
    report = compare(PROFILE, base=tmp_path).read_text()
    (row,) = _row(tmp_path)
    assert float(row["regenerated"]) == pytest.approx(np.mean([90.0, 86.0, 85.5]))
    assert float(row["std"]) == pytest.approx(np.std([90.0, 86.0, 85.5], ddof=1)) and row["seeds"] == "3"
    assert "not pooled" not in report and "regenerated twice" not in report
    # every part is named where the table is shown
    assert all(f"02_test.shard-s{s}" in report for s in range(3))


def test_overlapping_seeds_unrecorded_seeds_or_a_wrong_count_are_not_pooled(tmp_path):
    _part(tmp_path, "02_test.a", [90.0], [0])
    _part(tmp_path, "02_test.b", [86.0], [0])  # the same seed twice: a rerun, not a shard
    report = compare(PROFILE, base=tmp_path).read_text()
    assert "not pooled as seed shards: their `seeds` parameters overlap" in report
    assert "regenerated twice" in report and [r["seeds"] for r in _row(tmp_path)] == ["1"]

    _part(tmp_path, "02_test.b", [86.0], [1], recorded=False)
    assert "02_test.b's executed notebook records no `seeds` parameter" in compare(PROFILE, base=tmp_path).read_text()

    _part(tmp_path, "02_test.b", [86.0, 84.0], [1])  # a cell over two seeds from a part that lists one
    _part(tmp_path, "02_test.b", [86.0], [1, 2])
    report = compare(PROFILE, base=tmp_path).read_text()
    assert "02_test.b's cell counts '1' seeds, its parameters give the row 2" in report


def test_a_row_run_on_the_reduced_seed_list_pools_with_parts_that_add_seeds(tmp_path):
    # notebook 02's part `sparse-inertial` ran its row, which Table 3.11 does not repeat, on
    # `non_headline_seeds` [0] beside `seeds` [0, 1, 2]; parts -s1 and -s2 add seeds 1 and 2
    row = "Ours (Sparse, Inertial)"
    _part(tmp_path, "02_test.x", [74.0], [0, 1, 2], row=row, non_headline_seeds=[0])
    _part(tmp_path, "02_test.x-s1", [78.0], [1], row=row)
    _part(tmp_path, "02_test.x-s2", [76.0], [2], row=row)
    report = compare(PROFILE, base=tmp_path).read_text()
    (cell,) = _row(tmp_path, row)
    assert float(cell["regenerated"]) == pytest.approx(76.0) and cell["seeds"] == "3"
    assert float(cell["std"]) == pytest.approx(2.0) and "not pooled" not in report
    # named in seed order, though the part with seed 0 sorts after the others by name
    assert "02_test.x (seeds 0), 02_test.x-s1 (seeds 1), 02_test.x-s2 (seeds 2)" in report

    # the reduced list is that row's: it still may not overlap another part's seeds
    _part(tmp_path, "02_test.x-s1", [78.0], [1], row=row, non_headline_seeds=[0])
    assert "their `seeds` parameters overlap ([0, 0, 2])" in compare(PROFILE, base=tmp_path).read_text()


def test_a_headline_row_takes_seeds_though_the_part_records_a_reduced_list(tmp_path):
    # the parts sparse-skeleton-ais-s0 .. -s2 inherit `non_headline_seeds` [0], which their
    # headline row does not run on
    for seed, value in enumerate([93.0, 90.2, 91.9]):
        _part(tmp_path, f"02_test.s{seed}", [value], [seed], non_headline_seeds=[0])
    report = compare(PROFILE, base=tmp_path).read_text()
    (cell,) = _row(tmp_path)
    assert cell["seeds"] == "3" and "not pooled" not in report
    assert float(cell["regenerated"]) == pytest.approx(np.mean([93.0, 90.2, 91.9]))


def test_other_rows_and_cells_pass_unchanged(tmp_path):
    _part(tmp_path, "02_test.a", [90.0, 88.0], [0, 1])
    _part(tmp_path, "02_test.b", [86.0], [2])
    _part(tmp_path, "02_test.c", [70.0, 72.0, 74.0], [0, 1, 2], row="Ours (Dense, Fused)")
    compare(PROFILE, base=tmp_path)
    (fused,) = _row(tmp_path, "Ours (Dense, Fused)")
    assert (float(fused["regenerated"]), float(fused["std"]), fused["seeds"]) == (72.0, 2.0, "3")
    (ais,) = _row(tmp_path)
    assert float(ais["regenerated"]) == pytest.approx(88.0) and ais["seeds"] == "3"


def test_pooled_cells_keep_their_parts_epoch_budget_for_the_findings(tmp_path):
    video = F._VIDEO_63
    for seed, value in enumerate([50.0, 52.0]):  # pva in two one-seed parts of 24 epochs
        name = f"05_test.pva-s{seed}"
        out = Outputs(name, PROFILE, base=tmp_path)
        out.cells([Cell("6.3", "pva", video, value, "result", "%", "real", seeds=1)])
        out.table(f"runs_s{seed}", ["table", "row", "epochs"], [["6.3", "pva", 24]], source="real", caption="runs")
        nb = tmp_path / PROFILE / "notebooks"
        nb.mkdir(parents=True, exist_ok=True)
        (nb / f"{name}.ipynb").write_text(json.dumps({"metadata": {"thesis_lib": {"parameters": {"seeds": [seed]}}}}))
    out = Outputs("05_test.others", PROFILE, base=tmp_path)
    out.cells([Cell("6.3", r, video, 40.0, "result", "%", "real") for r in ("p", "v")])
    out.table("runs_others", ["table", "row", "epochs"], [["6.3", r, 6] for r in ("p", "v")], source="real",
              caption="runs")
    root = tmp_path / PROFILE
    cells, warnings = pool_seed_shards(read_regenerated(root), root)
    assert not warnings
    pva = next(c for c in cells if c.row == "pva")
    assert pva.value == 51.0 and pva.notebook_names == ("05_test.pva-s0", "05_test.pva-s1")
    pva_best = next(f for f in F.FINDINGS if f.id == "6-pva-best")
    (c,) = F.check_all(load_tables(), cells, F.epoch_budgets(root / "tables"), findings=[pva_best])
    assert "unequal training: 24 epochs pva; 6 epochs p, v" in c.notes
