"""Chapter 6 experiment: row specs against the thesis tables, the subset protocol on the real
label files, the skeleton cache, rendering, cells, and the notebook's parameters cell."""

import ast
import math

import nbformat
import numpy as np
import pytest

from thesis_lib import params as P
from thesis_lib.config import REPO_ROOT
from thesis_lib.data.pku_mmd import read_skeleton
from thesis_lib.data.pku_mmd_videos import load_skeleton, subset_protocol, validation_split
from thesis_lib.experiments import segmentation as seg
from thesis_lib.thesis.tables import load_tables

NOTEBOOK = REPO_ROOT / "notebooks" / "05_detr_segmentation.ipynb"


def test_every_row_spec_names_a_thesis_row_and_column():
    tables = load_tables()
    for table, specs in seg.TABLE_ROWS.items():
        for s in specs:
            for col in s.columns():
                assert tables[table].cell(s.row, col) is not None, (table, s.row, col)
    assert all(tables["6.6"].cell(r, seg.COLUMN_6_6) is not None for r in seg.SUMMARY_6_6)
    for s in seg.rows_of(list(seg.TABLE_ROWS)):
        assert tables[s.table].is_ours(s.row, next(iter(s.columns())))
    with pytest.raises(KeyError):  # a column name without its prefix is refused: the check above can fail
        tables["6.3"].cell("pva", "mAP_video")


def test_row_specs_map_to_the_representations_of_section_6_3_2():
    r = {(s.table, s.row, s.prefix.strip()): s for specs in seg.TABLE_ROWS.values() for s in specs}
    assert r["6.1", "grayJ", ""].representation() == dict(normalization="raw", features="p", encoding="grayJ", k=1,
                                                          order="file", second="none")
    assert r["6.2", "TSSI, nRM", "3×RGB"].key == r["6.3", "p", "nRM TSSI 3×RGB"].key  # the thesis prints equal values
    assert r["6.2", "Kinect v2, raw values", "grayC"].key == r["6.1", "grayC", ""].key
    assert r["6.4", "2×pa both", ""].second == "both" and r["6.4", "hybrid", ""].second == "hybrid"
    assert r["6.5", "sparse pa", ""].encoding == "sparse"
    assert r["6.5", "TSSI 4×RGB pa", ""].key == r["6.4", "4×pa", ""].key
    # 4 + 12 + 7 + 3 + 4 specs, 26 distinct representations
    assert len(seg.rows_of(["6.1", "6.2", "6.3", "6.4", "6.5"])) == 30
    assert len(seg.unique_representations(seg.rows_of(["6.1", "6.2", "6.3", "6.4", "6.5"]))) == 26


def test_subset_protocol_sizes_on_the_real_files(real_dataset):
    real_dataset("pku_mmd")
    cv = subset_protocol("cross_view")
    s = cv.sizes()
    assert (s["train_videos"], s["train_instances"], s["test_videos"], s["test_instances"]) == (142, 1158, 70, 566)
    assert (s["train_listed"], s["test_listed"], s["classes_present"]) == (717, 359, 36)
    assert cv.title == "PKU-MMD cross-view (available subset)" and not cv.complete
    assert all(v.name.endswith("M") for v in cv.test) and all(not v.name.endswith("M") for v in cv.train)
    cs = subset_protocol("cross_subject").sizes()
    assert (cs["train_videos"], cs["train_instances"], cs["test_videos"], cs["test_instances"]) == (190, 1534, 22, 190)
    fit, val = validation_split(cv.train, 0.2, seed=0)
    ids = lambda vs: {v.name[:4] for v in vs}  # noqa: E731
    assert not ids(fit) & ids(val) and len(fit) + len(val) == len(cv.train)


def test_the_skeleton_cache_returns_the_parsed_array_and_leaves_no_temporary_file(real_dataset, tmp_path):
    path = real_dataset("pku_mmd") / "PKU_Skeleton_Renew" / "0036-M.txt"
    first = load_skeleton(path, tmp_path)
    again = load_skeleton(path, tmp_path)
    assert np.array_equal(first.data, read_skeleton(path).data) and np.array_equal(again.data, first.data)
    assert again.extra["view"] == "M" and again.layout == "ntu25"
    assert [p.suffix for p in tmp_path.iterdir()] == [".npz"]


def test_render_video_sizes_and_frames_per_column(real_dataset):
    from thesis_lib.data.pku_mmd import read_labels

    base = real_dataset("pku_mmd")
    sample = read_skeleton(base / "PKU_Skeleton_Renew" / "0036-M.txt")
    labels = read_labels(base / "Train_Label_PKU_final" / "0036-M.txt")
    spec = seg.TABLE_ROWS["6.3"][5]
    v = seg.render_video(sample, labels, spec.representation(), height=48, frames_per_px=2.0)
    t = sample.data.shape[1]
    assert v.image.shape == (48, math.ceil(t / 2), 3) and v.image.dtype == np.uint8
    assert v.frames_per_px == pytest.approx(t / math.ceil(t / 2)) and len(v.labels) == 7


def _fake_result(map_action, map_video):
    metrics = {"mAP_action": map_action, "mAP_action_present": 2 * map_action, "mAP_video": map_video, "F1": 0.1,
               "2D-AP": 0.1}
    return seg.RunResult("x", metrics, {}, None, 1.0, 1)


def test_cells_are_results_in_percent_with_table_6_6_repeated():
    specs = seg.rows_of(["6.3", "6.4"])
    results = {s.key: _fake_result(0.1, 0.2) for s in specs}
    results[seg.TABLE_ROWS["6.3"][5].key] = _fake_result(0.3, 0.77)
    cells = seg.cells(specs, results, "PKU-MMD cross-view (available subset)")
    assert {c.kind for c in cells} == {"result"} and {c.unit for c in cells} == {"%"}
    pva = [c for c in cells if c.table == "6.3" and c.row == "pva"]
    assert {c.column: c.value for c in pva} == {"nRM TSSI 3×RGB mAP_action": pytest.approx(30.0),
                                               "nRM TSSI 3×RGB mAP_video": pytest.approx(77.0)}
    six = {c.row: c.value for c in cells if c.table == "6.6"}
    assert six == {"nRM TSSI 3×RGB pva (ours)": pytest.approx(77.0), "nRM TSSI 2×RGB pa both (ours)": pytest.approx(20.0)}
    assert all("available subset" in c.note for c in cells)
    assert not any(c.column == "height" for c in cells)  # the heights are notebook 01's property cells


def test_headline_rows_train_longer():
    from thesis_lib.training.detection import DetectionTrainConfig

    st = seg.Settings(train=DetectionTrainConfig(epochs=3), headline_epochs=9)
    assert st.for_spec(seg.TABLE_ROWS["6.3"][5]).train.epochs == 9
    assert st.for_spec(seg.TABLE_ROWS["6.3"][0]).train.epochs == 3


def test_rows_of_splits_a_table_into_its_headline_and_ablation_rows():
    every = seg.rows_of(["6.3", "6.4"])
    head, rest = seg.rows_of(["6.3", "6.4"], "headline"), seg.rows_of(["6.3", "6.4"], "ablation")
    assert [(s.table, s.row) for s in head] == list(seg.HEADLINE)
    assert len(head) + len(rest) == len(every) and not set(head) & set(rest)
    assert seg.rows_of(["6.1"], "headline") == []  # no headline row there
    with pytest.raises(ValueError, match="rows must be"):
        seg.rows_of(["6.3"], "best")


def test_notebook_parameters_cell_matches_its_schema():
    book = nbformat.read(str(NOTEBOOK), as_version=4)
    code = [c for c in book.cells if c.cell_type == "code"]
    assert all(not c.get("outputs") and c.get("execution_count") is None for c in code)
    (cell,) = [c for c in code if "parameters" in c.metadata.get("tags", [])]
    values = {t.id: ast.literal_eval(n.value) for n in ast.parse(cell.source).body if isinstance(n, ast.Assign)
              for t in n.targets}
    fields = P.fields("05_detr_segmentation")
    assert list(values) == list(fields)
    for k, v in values.items():
        P._check(NOTEBOOK, k, v, fields[k])
    for profile in ("smoke", "default", "thesis"):
        assert P.load_params("05_detr_segmentation", profile)["require_real"] is (profile == "thesis")


def test_default_model_is_the_committed_probe_winner(committed_table):
    # The default's two_stage / dn_groups are the best validation variant of the model probe that the
    # part tables-6-1-6-2 runs and commits: this fails when the record and the parameters part.
    parts = P.load_parts("05_detr_segmentation", "default")
    rows = committed_table("6_detr_variants")
    variants = {v["name"]: v for v in parts["tables-6-1-6-2"]["probe_variants"]}
    assert set(variants) == {r["variant"] for r in rows}
    best = variants[max(rows, key=lambda r: float(r["mAP_video"]))["variant"]]
    for name, p in parts.items():
        assert (p["two_stage"], p["dn_groups"]) == (best.get("two_stage", False), best.get("dn_groups", 0)), name
    assert [n for n, p in parts.items() if p["probe_variants"]] == ["tables-6-1-6-2"]  # the probe runs once
