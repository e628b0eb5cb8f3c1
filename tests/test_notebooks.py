"""Every chapter notebook runs end to end in the smoke profile, and source notebooks carry no outputs."""

import json

import nbformat
import pytest

from thesis_lib import regenerate as rg

NOTEBOOKS = rg.notebooks(staged=True)  # staged chapters run in the smoke profile too


@pytest.mark.parametrize("nb", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_source_notebook_has_no_outputs_and_a_parameters_cell(nb):
    book = nbformat.read(str(nb), as_version=4)
    code = [c for c in book.cells if c.cell_type == "code"]
    assert all(not c.get("outputs") and c.get("execution_count") is None for c in code), f"{nb.name} has outputs"
    tagged = [c for c in code if "parameters" in c.metadata.get("tags", [])]
    assert len(tagged) == 1, f"{nb.name}: expected one cell tagged 'parameters'"
    for name in ("profile", "data_root", "results_base", "seed"):
        assert f"{name} =" in tagged[0].source, f"{nb.name}: parameters cell lacks {name}"


@pytest.mark.parametrize("nb", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_source_notebook_cells_have_unique_ids(nb):
    # nbformat 4.5 cells need an id: without one every read warns MissingIDFieldWarning and
    # papermill's executed copy gets fresh random ids, so outputs do not diff cell by cell
    cells = json.loads(nb.read_text(encoding="utf-8"))["cells"]
    ids = [c.get("id") for c in cells]
    assert None not in ids, f"{nb.name}: cell {ids.index(None)} has no id"
    assert len(set(ids)) == len(ids), f"{nb.name}: duplicate cell ids"


@pytest.mark.notebook
@pytest.mark.parametrize("nb", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_notebook_runs_in_smoke_profile(nb, tmp_path):
    rg.regenerate("smoke", only=[nb.stem], base=tmp_path, force=True, progress=False, staged=True)
    assert (tmp_path / "smoke" / "notebooks" / nb.name).exists()
    assert (tmp_path / "smoke" / "REPORT.md").exists()


@pytest.mark.parametrize("profile", ["smoke", "default", "thesis"])
@pytest.mark.parametrize("nb", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_every_notebook_has_parameters_for_every_profile(nb, profile):
    # So plain `papermill -f params/<profile>/<nb>.yaml` runs the profile it names.
    from thesis_lib.config import load_params, params_path

    assert params_path(profile, nb.stem).exists(), f"missing {params_path(profile, nb.stem)}"
    assert load_params(profile, nb.stem).get("profile") == profile


def test_staged_notebooks_are_not_part_of_the_default_run(tmp_path):
    staged = tmp_path / "staged"
    staged.mkdir()
    for path in (tmp_path / "01_a.ipynb", staged / "03_b.ipynb"):
        nbformat.write(nbformat.v4.new_notebook(), str(path))
    assert [p.name for p in rg.notebooks(directory=tmp_path)] == ["01_a.ipynb"]
    assert [p.name for p in rg.notebooks(directory=tmp_path, staged=True)] == ["01_a.ipynb", "03_b.ipynb"]
    assert [p.name for p in rg.notebooks(["03"], directory=tmp_path, staged=True)] == ["03_b.ipynb"]
