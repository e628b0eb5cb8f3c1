"""Notebook parameters: base + per-profile overrides, validated against one schema per notebook."""

import ast
import dataclasses

import nbformat
import pytest
import yaml

from thesis_lib import config, params as P
from thesis_lib.regenerate import notebooks

PATHS = {p.stem: p for p in notebooks(staged=True)}  # staged chapters have schemas too
NOTEBOOKS = list(PATHS)


def _parameters_cell(name: str) -> dict:
    """Name -> value of every assignment in the notebook's ``parameters`` cell."""
    book = nbformat.read(str(PATHS[name]), as_version=4)
    (cell,) = [c for c in book.cells if "parameters" in c.metadata.get("tags", [])]
    out = {}
    for node in ast.parse(cell.source).body:
        if isinstance(node, ast.Assign):
            for target in node.targets:
                out[target.id] = ast.literal_eval(node.value)
    return out


def test_every_notebook_has_a_schema_and_every_schema_a_notebook():
    assert sorted(P.SCHEMAS) == sorted(NOTEBOOKS)


@pytest.mark.parametrize("name", sorted(P.SCHEMAS))
def test_schema_matches_the_notebooks_parameters_cell(name):
    # Once a key is added to the cell (or the schema) the other must follow, or papermill would
    # inject a parameter the notebook ignores.
    cell = _parameters_cell(name)
    schema = set(P.fields(name))
    assert not schema - set(cell), f"{name}: in the schema, not in the parameters cell: {sorted(schema - set(cell))}"
    assert not set(cell) - schema, f"{name}: in the parameters cell, not in the schema: {sorted(set(cell) - schema)}"
    for key, value in cell.items():  # the cell's interactive values are of the schema's types too
        P._check(PATHS[name], key, value, P.fields(name)[key])


@pytest.mark.parametrize("name", sorted(P.SCHEMAS))
def test_every_schema_has_the_common_fields_and_declares_its_data(name):
    fields = P.fields(name)
    assert list(fields)[:5] == ["profile", "data_root", "results_base", "seed", "require_real"]
    schema = P.schema(name)
    assert schema.DATASETS, f"{name}: declares no data folders"
    assert set(schema.DATASETS) | set(schema.OPTIONAL_DATASETS) <= set(config.DATA_FOLDERS) | {
        "etri_activity3d", "toyota_smarthome", "uav_human", "kinetics_skeleton"}


@pytest.mark.parametrize("profile", config.PROFILES)
@pytest.mark.parametrize("name", sorted(P.SCHEMAS))
def test_every_profile_loads_and_validates(name, profile):
    p = P.load_params(name, profile)
    assert list(p) == list(P.fields(name)), "base order, every field"
    assert p["profile"] == profile
    assert p["require_real"] is (profile == "thesis")
    assert config.load_params(profile, name) == p  # the config entry point delegates


@pytest.mark.parametrize("name", sorted(P.SCHEMAS))
def test_base_defaults_and_overrides_are_minimal_and_explained(name):
    base_text = P.base_path(name).read_text()
    base = yaml.safe_load(base_text)
    assert base["require_real"] is False
    for line in base_text.splitlines():
        if line and not line.startswith((" ", "#")):
            assert "#" in line, f"{P.base_path(name)}: no comment on {line!r}"
    for profile in config.PROFILES:
        path = P.override_path(name, profile)
        text = path.read_text()
        assert text.startswith("# "), f"{path}: must open with a comment on what the profile is for"
        override = yaml.safe_load(text)
        assert override["profile"] == profile  # so plain papermill -f base -f override runs it
        redundant = [k for k, v in override.items() if k not in ("profile", P.PARTS) and base[k] == v]
        assert not redundant, f"{path}: {redundant} repeat the base value"
        if profile == "thesis":
            assert override.get("require_real") is True, f"{path}: the thesis profile must set require_real: true"


def test_parts_are_refused_for_a_notebook_without_a_part_parameter(params_dir):
    # 06_simitate has no part field: parts there are refused, naming the file
    _append(params_dir / "smoke" / "06_simitate.yaml", "parts: {a: {seed: 1}}\n")
    with pytest.raises(P.ParamsError, match=r"smoke/06_simitate.yaml.*no 'part' parameter"):
        P.load_parts("06_simitate", "smoke")


def test_the_default_chapter_6_run_is_four_parts_that_cover_its_rows():
    parts = P.load_parts("05_detr_segmentation", "default")
    assert list(parts) == ["tables-6-1-6-2", "tables-6-3-6-5", "headline-pva", "headline-2pa-both"]
    assert all(p["part"] == name and p["profile"] == "default" for name, p in parts.items())
    from thesis_lib.experiments.segmentation import rows_of

    def trained(p):
        return [(s.table, s.row, s.prefix) for s in rows_of(p["tables"], p["rows"])]
    rows = [r for p in parts.values() for r in trained(p)]
    every = trained({"tables": P.load_params("05_detr_segmentation", "default")["tables"], "rows": None})
    assert sorted(rows) == sorted(every)  # every row of every table, each once
    assert [p["framewise"] for p in parts.values()] == [False, False, True, False]  # the baseline row runs once
    assert P.load_parts("05_detr_segmentation", "smoke") == {}  # smoke: one run
    assert "parts" not in P.load_params("05_detr_segmentation", "default")  # the runner's key, not a parameter


@pytest.mark.parametrize("parts, match", [
    ("parts: {Bad_Name: {tables: []}}", "part name 'Bad_Name'"),
    ("parts: {a: {tabels: []}}", "part 'a': unknown parameter 'tabels' \\(did you mean 'tables'\\?\\)"),
    ("parts: {a: {tables: 3}}", "tables"),
    ("parts: {a: {part: b}}", "unknown parameter 'part'"),
])
def test_a_bad_part_is_an_error_naming_the_file(tmp_path, monkeypatch, parts, match):
    for rel in ("05_detr_segmentation.yaml", "default/05_detr_segmentation.yaml"):
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / rel).write_text((P.PARAMS_DIR / rel).read_text())
    monkeypatch.setattr(P, "PARAMS_DIR", tmp_path)
    (tmp_path / "default/05_detr_segmentation.yaml").write_text("# x\nprofile: default\n" + parts + "\n")
    with pytest.raises(P.ParamsError, match=match):
        P.load_parts("05_detr_segmentation", "default")


@dataclasses.dataclass(frozen=True)
class _Pooled(P.NotebookParams):
    """A made-up notebook whose parts may pool earlier ones."""

    part: str | None
    seeds: list[int]
    pool: list[str]


@pytest.mark.parametrize("parts, match", [
    ("parts: {s0: {seeds: [0]}, s1: {seeds: [1]}, both: {pool: [s0, s1]}}", None),
    ("parts: {both: {pool: [s0]}, s0: {seeds: [0]}}", r"part 'both': pool names \['s0'\], not parts defined "
                                                        r"before it \(before it: \[\]\)"),
    ("parts: {s0: {pool: [s0]}}", r"part 's0': pool names \['s0'\]"),
    ("parts: {s0: {seeds: [0]}, both: {pool: [s0, s9]}}", r"99_pooled.yaml: part 'both': pool names \['s9'\].*"
                                                           r"\(before it: \['s0'\]\)"),
])
def test_a_part_pools_only_parts_defined_before_it(tmp_path, monkeypatch, parts, match):
    monkeypatch.setattr(P, "PARAMS_DIR", tmp_path)
    monkeypatch.setitem(P.SCHEMAS, "99_pooled", _Pooled)
    (tmp_path / "smoke").mkdir()
    (tmp_path / "99_pooled.yaml").write_text(
        "profile: default\ndata_root: null\nresults_base: null\nseed: 0\nrequire_real: false\npart: null\n"
        "seeds: [0, 1]\npool: []\n")
    (tmp_path / "smoke" / "99_pooled.yaml").write_text("profile: smoke\n" + parts + "\n")
    if match is None:
        got = P.load_parts("99_pooled", "smoke")
        assert [(p["seeds"], p["pool"]) for p in got.values()] == [([0], []), ([1], []), ([0, 1], ["s0", "s1"])]
        return
    with pytest.raises(P.ParamsError, match=match):
        P.load_parts("99_pooled", "smoke")


@pytest.fixture
def params_dir(tmp_path, monkeypatch):
    """A params/ folder of one notebook, 06_simitate, to break in each test."""
    for rel in ("06_simitate.yaml", "smoke/06_simitate.yaml"):
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / rel).write_text((P.PARAMS_DIR / rel).read_text())
    monkeypatch.setattr(P, "PARAMS_DIR", tmp_path)
    return tmp_path


def _append(path, text):
    path.write_text(path.read_text() + text)


def test_a_misspelt_key_names_the_key_the_file_and_the_closest_key(params_dir):
    _append(params_dir / "smoke" / "06_simitate.yaml", "ik_iteration: 3\n")
    with pytest.raises(P.ParamsError) as e:
        P.load_params("06_simitate", "smoke")
    msg = str(e.value)
    assert "'ik_iteration'" in msg and str(params_dir / "smoke" / "06_simitate.yaml") in msg
    assert "did you mean 'ik_iterations'" in msg


def test_a_wrong_type_names_the_key_the_file_and_the_type(params_dir):
    _append(params_dir / "smoke" / "06_simitate.yaml", "ik_tolerance: 1e-4\n")  # YAML 1.1: a string
    with pytest.raises(P.ParamsError, match=r"smoke/06_simitate.yaml: parameter 'ik_tolerance' must be float, "
                                            r"got str '1e-4' \(YAML reads"):
        P.load_params("06_simitate", "smoke")
    base = params_dir / "06_simitate.yaml"
    base.write_text(base.read_text().replace("place_seeds: 5", "place_seeds: true"))
    with pytest.raises(P.ParamsError, match=r"06_simitate.yaml: parameter 'place_seeds' must be int, got bool"):
        P.load_params("06_simitate", "smoke")


def test_nested_types_and_literals_are_checked(params_dir):
    _append(params_dir / "smoke" / "06_simitate.yaml", "robots: [panda, 3]\n")
    with pytest.raises(P.ParamsError, match=r"'robots' must be list\[str\]"):
        P.load_params("06_simitate", "smoke")
    assert P._is({"sparse": 32}, P.fields("02_cnn_action_recognition")["image_size"])
    assert not P._is({"sparse": "32"}, P.fields("02_cnn_action_recognition")["image_size"])
    assert not P._is("rmsprop", P.fields("02_cnn_action_recognition")["optimizer"])
    assert P._is(1, P.fields("02_cnn_action_recognition")["lr"])  # an integer is a float


def test_missing_keys_wrong_profile_and_unknown_notebooks_are_refused(params_dir):
    base = params_dir / "06_simitate.yaml"
    base.write_text(base.read_text().replace("rho: 0.6", ""))
    with pytest.raises(P.ParamsError, match=r"missing parameter\(s\) \['rho'\]"):
        P.load_params("06_simitate", "smoke")
    with pytest.raises(P.ParamsError, match="missing parameters file"):
        P.load_params("06_simitate", "thesis")
    with pytest.raises(P.ParamsError, match="no parameter schema for notebook '07_x'"):
        P.load_params("07_x", "smoke")
    with pytest.raises(ValueError, match="unknown profile"):
        P.load_params("06_simitate", "fast")


def test_an_override_naming_another_profile_is_refused(params_dir):
    path = params_dir / "smoke" / "06_simitate.yaml"
    path.write_text(path.read_text().replace("profile: smoke", "profile: thesis"))
    with pytest.raises(P.ParamsError, match="profile 'thesis', but the file is for 'smoke'"):
        P.load_params("06_simitate", "smoke")


def test_schemas_are_frozen_dataclasses_without_defaults():
    # One copy of the defaults: the base YAML, not the dataclass.
    for cls in P.SCHEMAS.values():
        assert all(f.default is dataclasses.MISSING for f in dataclasses.fields(cls)), cls
