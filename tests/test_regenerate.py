"""The papermill runner: executes notebooks, records provenance, skips unchanged ones, names failing cells."""

import json

import nbformat
import pytest

from thesis_lib import regenerate as rg


def _notebook(path, body: str):
    nb = nbformat.v4.new_notebook()
    params = nbformat.v4.new_code_cell('profile = "smoke"\ndata_root = None\nresults_base = None\nseed = 0')
    params.metadata["tags"] = ["parameters"]
    nb.cells = [nbformat.v4.new_markdown_cell("# test"), params, nbformat.v4.new_code_cell(body)]
    nbformat.write(nb, str(path))


GOOD = """
from thesis_lib.outputs import Outputs
out = Outputs("01_good", profile, base=results_base)
out.rows("3.4", [{"row": "Ours (Sparse, Skeleton)", "column": "Accuracy", "value": 50.0, "std": 1.0}],
         source="synthetic", seeds=3)
out.table("counts", ["a", "b"], [[1, 2]], source="synthetic")
"""


@pytest.mark.slow
def test_runner_executes_records_and_skips(tmp_path, capsys):
    nbdir = tmp_path / "nbs"
    nbdir.mkdir()
    _notebook(nbdir / "01_good.ipynb", GOOD)
    base = tmp_path / "results"
    rg.regenerate("smoke", base=base, notebook_dir=nbdir, progress=False)
    root = base / "smoke"
    executed = nbformat.read(str(root / "notebooks" / "01_good.ipynb"), as_version=4)
    assert executed.metadata["thesis_lib"]["profile"] == "smoke"
    assert executed.metadata["thesis_lib"]["parameters"]["results_base"] == str(base.resolve())
    manifest = json.loads((root / "manifest" / "01_good.json").read_text())
    assert "thesis_lib/outputs.py" in manifest["modules"]
    assert manifest["outputs"]["tables/counts.csv"]["source"] == "synthetic"
    assert (root / "regenerated" / "01_good.csv").read_text().count("\n") == 2
    assert (root / "REPORT.md").exists()
    capsys.readouterr()
    rg.regenerate("smoke", base=base, notebook_dir=nbdir, progress=False)
    assert "unchanged since its last run, skipped" in capsys.readouterr().out
    # A change to the notebook makes it run again.
    _notebook(nbdir / "01_good.ipynb", GOOD + "\nx = 1\n")
    rg.regenerate("smoke", base=base, notebook_dir=nbdir, progress=False)
    assert "01_good: done" in capsys.readouterr().out


@pytest.mark.slow
def test_runner_names_the_failing_notebook_and_cell(tmp_path):
    nbdir = tmp_path / "nbs"
    nbdir.mkdir()
    _notebook(nbdir / "02_bad.ipynb", "raise ValueError('boom in the data')")
    with pytest.raises(rg.NotebookFailed, match=r"02_bad.ipynb: cell \d+ raised ValueError: boom in the data"):
        rg.regenerate("smoke", base=tmp_path / "r", notebook_dir=nbdir, progress=False)
    assert (tmp_path / "r" / "smoke" / "notebooks" / "02_bad.FAILED.ipynb").exists()


def test_only_selects_by_name_or_number(tmp_path):
    for name in ("00_a", "01_b"):
        _notebook(tmp_path / f"{name}.ipynb", "pass")
    assert [p.stem for p in rg.notebooks(["01"], tmp_path)] == ["01_b"]
    assert [p.stem for p in rg.notebooks(["00_a"], tmp_path)] == ["00_a"]
    with pytest.raises(SystemExit, match="unknown notebook"):
        rg.notebooks(["07"], tmp_path)
