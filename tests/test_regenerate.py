"""The papermill runner: executes notebooks, records provenance, skips unchanged ones, names failing cells."""

import dataclasses
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import nbformat
import pytest

from thesis_lib import config, regenerate as rg


def _notebook(path, body: str):
    nb = nbformat.v4.new_notebook()
    params = nbformat.v4.new_code_cell('profile = "smoke"\ndata_root = None\nresults_base = None\nseed = 0')
    params.metadata["tags"] = ["parameters"]
    nb.cells = [nbformat.v4.new_markdown_cell("# test"), params, nbformat.v4.new_code_cell(body)]
    nbformat.write(nb, str(path))


GOOD = """
from thesis_lib.experiments.base import Cell
from thesis_lib.outputs import Outputs
out = Outputs("01_good", profile, base=results_base)
out.cells([Cell("3.4", "Ours (Sparse, Skeleton)", "Accuracy", 50.0, "result", "%", "synthetic", std=1.0, seeds=3)])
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
    # paths reach the kernel relative to the notebook's folder: no absolute path in the record
    assert executed.metadata["thesis_lib"]["parameters"]["results_base"] == "../results"
    pm = executed.metadata["papermill"]
    assert not any(str(pm[k]).startswith("/") for k in ("input_path", "output_path"))
    assert not executed.metadata["thesis_lib"]["parameters"]["data_root"].startswith("/")
    manifest = json.loads((root / "manifest" / "01_good.json").read_text())
    assert "thesis_lib/outputs.py" in manifest["modules"]
    assert manifest["outputs"]["tables/counts.csv"]["source"] == "synthetic"
    assert (root / "regenerated" / "01_good.csv").read_text().count("\n") == 2
    assert (root / "REPORT.md").exists()
    assert "<!DOCTYPE html>" in (root / "notebooks" / "01_good.html").read_text()  # the browser copy
    capsys.readouterr()
    rg.regenerate("smoke", base=base, notebook_dir=nbdir, progress=False)
    assert "unchanged since its last run, skipped" in capsys.readouterr().out
    # A change to the notebook makes it run again.
    _notebook(nbdir / "01_good.ipynb", GOOD + "\nx = 1\n")
    rg.regenerate("smoke", base=base, notebook_dir=nbdir, progress=False)
    assert "01_good: done" in capsys.readouterr().out
    # A table the notebook no longer writes does not outlive the rerun.
    assert (root / "tables" / "counts.csv").exists()
    _notebook(nbdir / "01_good.ipynb", GOOD.replace('out.table("counts", ["a", "b"], [[1, 2]], source="synthetic")', ""))
    rg.regenerate("smoke", base=base, notebook_dir=nbdir, progress=False)
    assert not list((root / "tables").glob("counts.*")) and (root / "regenerated" / "01_good.csv").exists()


def _parted_notebook(nbdir, body: str, monkeypatch, parts) -> Path:
    """``nbdir/01_parted.ipynb`` with a ``part`` parameter, run in ``parts`` as params.load_parts
    gives them for a profile file with ``parts: {a: {}, b: {}, ...}``."""
    nbdir.mkdir(exist_ok=True)
    nb = nbdir / "01_parted.ipynb"
    _notebook(nb, body)
    book = nbformat.read(str(nb), as_version=4)
    book.cells[1].source += "\npart = None"
    nbformat.write(book, str(nb))
    monkeypatch.setattr(rg, "jobs_for", lambda nb, profile, root: [
        rg._make_job(nb, profile, root, p, {"part": p}) for p in parts])
    return nb


PARTED = """
from thesis_lib.experiments.base import Cell
from thesis_lib.outputs import Outputs
out = Outputs("01_parted" + (f".{part}" if part else ""), profile, base=results_base)
out.cells([Cell("3.4", "Ours (Sparse, Skeleton)" if part == "a" else "Ours (Dense, Skeleton)", "Accuracy", 50.0,
                "result", "%", "synthetic")])
"""


@pytest.mark.slow
def test_a_notebook_in_parts_runs_records_and_skips_each_part_on_its_own(tmp_path, monkeypatch, capsys):
    nbdir = tmp_path / "nbs"
    _parted_notebook(nbdir, PARTED, monkeypatch, ("a", "b"))
    base = tmp_path / "results"
    root = base / "smoke"
    rg.regenerate("smoke", base=base, notebook_dir=nbdir, progress=False)
    for p in ("a", "b"):
        executed = nbformat.read(str(root / "notebooks" / f"01_parted.{p}.ipynb"), as_version=4)
        assert executed.metadata["thesis_lib"]["parameters"]["part"] == p
        assert (root / "manifest" / f"01_parted.{p}.json").exists()
        assert json.loads((root / ".state" / f"01_parted.{p}.json").read_text())["fingerprint"]
    report = (root / "REPORT.md").read_text()
    assert "Ours (Sparse, Skeleton)" in report and "Ours (Dense, Skeleton)" in report  # both parts' cells
    assert not (root / "notebooks" / "01_parted.ipynb").exists()
    capsys.readouterr()
    rg.regenerate("smoke", only=["01.b"], base=base, notebook_dir=nbdir, progress=False, force=True)
    out = capsys.readouterr().out
    assert "1 of 1 notebook(s) to run" in out and "01_parted.b (profile smoke)" in out
    rg.regenerate("smoke", base=base, notebook_dir=nbdir, progress=False)
    assert capsys.readouterr().out.count("unchanged since its last run, skipped") == 2
    # a fresh clone has the committed records only: nothing reruns
    assert all((root / "records" / f"01_parted.{p}.json").is_file() for p in ("a", "b"))
    shutil.rmtree(root / ".state")
    rg.regenerate("smoke", base=base, notebook_dir=nbdir, progress=False)
    assert capsys.readouterr().out.count("unchanged since its last run, skipped") == 2
    # part b is dropped from the profile: its outputs go once a run succeeds, and the report forgets it
    _parted_notebook(nbdir, PARTED, monkeypatch, ("a",))
    rg.regenerate("smoke", base=base, notebook_dir=nbdir, progress=False)
    out = capsys.readouterr().out
    assert "01_parted.b: no such notebook part any more; removed its 5 file(s)" in out
    assert not list(root.rglob("01_parted.b*")) and (root / "regenerated" / "01_parted.a.csv").exists()
    report = (root / "REPORT.md").read_text()
    assert "notebooks/01_parted.a.ipynb" in report and "01_parted.b" not in report


def _manifest(root, name, outputs):
    (root / "manifest").mkdir(parents=True, exist_ok=True)
    (root / "manifest" / f"{name}.json").write_text(json.dumps({"outputs": {o: {} for o in outputs}}))


def test_output_collisions_name_the_other_run_and_the_shared_files(tmp_path):
    _manifest(tmp_path, "04_x.a", ["tables/t.md", "tables/t.csv", "tables/a.md"])
    _manifest(tmp_path, "04_x.b", ["tables/t.md", "tables/t.csv", "tables/b.md"])
    _manifest(tmp_path, "04_x.c", ["tables/c.md"])
    job = rg._make_job(tmp_path / "04_x.ipynb", "smoke", tmp_path, "a", {})
    assert rg.output_collisions(job, tmp_path) == {"04_x.b": ["tables/t.csv", "tables/t.md"]}
    # a run still to finish in this call has its previous manifest: it checks against ours when it finishes
    assert rg.output_collisions(job, tmp_path, frozenset({"04_x.b"})) == {}


SHARED = PARTED + """
out.table("shared" + (f"_{part}" if tagged else ""), ["a"], [[1]], source="synthetic")
"""


@pytest.mark.slow
@pytest.mark.parametrize("workers", [1, 2])
def test_two_parts_writing_one_output_fail_unrecorded_until_one_is_renamed(tmp_path, monkeypatch, workers):
    nbdir = tmp_path / "nbs"
    _parted_notebook(nbdir, "tagged = False\n" + SHARED, monkeypatch, ("a", "b"))
    base = tmp_path / "results"
    root = base / "smoke"
    with pytest.raises(rg.NotebookFailed, match=r"01_parted\.[ab] writes what another run also writes.*"
                                                 r"01_parted\.[ab]: tables/shared\.csv"):
        rg.regenerate("smoke", base=base, notebook_dir=nbdir, progress=False, workers=workers)
    # the first to finish is recorded; the one that clashed with it is not, so it runs again next time
    marks = [bool(json.loads((root / ".state" / f"01_parted.{p}.json").read_text())["fingerprint"]) for p in "ab"]
    assert sorted(marks) == [False, True]
    assert [(root / "records" / f"01_parted.{p}.json").exists() for p in "ab"] == marks
    _parted_notebook(nbdir, "tagged = True\n" + SHARED, monkeypatch, ("a", "b"))
    rg.regenerate("smoke", base=base, notebook_dir=nbdir, progress=False, workers=workers)
    assert all((root / "records" / f"01_parted.{p}.json").exists() for p in "ab")
    assert (root / "tables" / "shared_a.csv").exists() and (root / "tables" / "shared_b.csv").exists()
    assert not (root / "tables" / "shared.csv").exists()


def test_obsolete_runs_are_found_and_only_their_unclaimed_outputs_removed(tmp_path, monkeypatch, capsys):
    nb = tmp_path / "03_x.ipynb"
    _notebook(nb, "pass")
    root = tmp_path / "smoke"
    jobs = [rg._make_job(nb, "smoke", root, p, {"part": p}) for p in ("a", "b")]
    written = {"a": ["tables/shared.md", "tables/a.md"], "b": ["tables/b.md"], "old": ["tables/shared.md", "tables/old.md"],
               None: ["tables/whole.md"]}
    for part, outputs in written.items():
        name = rg.part_name(nb, part)
        for rel in outputs + [f"notebooks/{name}.ipynb", f"records/{name}.json"]:
            (root / rel).parent.mkdir(parents=True, exist_ok=True)
            (root / rel).write_text("{}")
        (root / "manifest").mkdir(exist_ok=True)
        (root / "manifest" / f"{name}.json").write_text(json.dumps({"outputs": {o: {} for o in outputs}}))
    (root / "records" / "03_xy.json").write_text("{}")  # another notebook whose name starts alike
    # the part `old` and the notebook's unparted run are no jobs any more, and the dry run says so
    assert rg.obsolete([nb], jobs, root) == ["03_x", "03_x.old"]
    monkeypatch.setattr(rg, "notebooks", lambda *a, **k: [nb])
    monkeypatch.setattr(rg, "jobs_for", lambda nb, profile, root: jobs)
    monkeypatch.setattr(rg, "emulated_bf16", lambda: None)
    from thesis_lib.__main__ import main

    assert main(["regenerate", "--dry-run", "--profile", "smoke", "--results-base", str(tmp_path)]) == 0
    assert "03_x.old: no such notebook part any more; the next run removes its outputs" in capsys.readouterr().out
    removed = rg.remove_obsolete(["03_x", "03_x.old"], jobs, root)
    assert sorted(p.relative_to(root).as_posix() for p in removed) == [
        "manifest/03_x.json", "manifest/03_x.old.json", "notebooks/03_x.ipynb", "notebooks/03_x.old.ipynb",
        "records/03_x.json", "records/03_x.old.json", "tables/old.md", "tables/whole.md"]
    assert (root / "tables" / "shared.md").exists()  # part a wrote it too
    assert rg.obsolete([nb], jobs, root) == []
    # a rerun of part a first removes what its last run wrote, but for what b also lists
    (root / "manifest" / "03_x.b.json").write_text(json.dumps({"outputs": {"tables/b.md": {}, "tables/a.md": {}}}))
    assert rg.clear_previous_outputs(jobs[0], root) == [root / "tables" / "shared.md"]
    assert (root / "tables" / "a.md").exists() and (root / "manifest" / "03_x.a.json").exists()
    assert rg.clear_previous_outputs(rg._make_job(nb, "smoke", root, "new", {"part": "new"}), root) == []


def test_the_default_chapter_6_run_is_four_jobs_with_their_own_records(tmp_path):
    nb = rg.NOTEBOOK_DIR / "05_detr_segmentation.ipynb"
    jobs = rg.jobs_for(nb, "default", tmp_path)
    assert [j.name for j in jobs] == ["05_detr_segmentation.tables-6-1-6-2", "05_detr_segmentation.tables-6-3-6-5",
                                      "05_detr_segmentation.headline-pva", "05_detr_segmentation.headline-2pa-both"]
    assert len({j.state for j in jobs}) == 4 and all(j.params["part"] for j in jobs)
    assert [j.name for j in rg.select(jobs, ["05.tables-6-3-6-5"])] == ["05_detr_segmentation.tables-6-3-6-5"]
    assert rg.select(jobs, ["05"]) == jobs
    with pytest.raises(SystemExit, match="unknown part"):
        rg.select(jobs, ["05.nope"])
    assert [j.name for j in rg.jobs_for(nb, "smoke", tmp_path)] == ["05_detr_segmentation"]  # smoke: one run


@pytest.mark.slow
def test_runner_names_the_failing_notebook_and_cell(tmp_path):
    nbdir = tmp_path / "nbs"
    nbdir.mkdir()
    _notebook(nbdir / "02_bad.ipynb", "raise ValueError('boom in the data')")
    with pytest.raises(rg.NotebookFailed, match=r"02_bad.ipynb: cell \d+ raised ValueError: boom in the data"):
        rg.regenerate("smoke", base=tmp_path / "r", notebook_dir=nbdir, progress=False)
    assert (tmp_path / "r" / "smoke" / "notebooks" / "02_bad.FAILED.ipynb").exists()
    assert "boom in the data" in (tmp_path / "r" / "smoke" / "notebooks" / "02_bad.FAILED.html").read_text()


AT_ONCE = """
import os, time
from pathlib import Path
from thesis_lib.experiments.base import Cell
from thesis_lib.outputs import Outputs
flags = Path(results_base) / "flags"
flags.mkdir(parents=True, exist_ok=True)
(flags / f"{part}.threads").write_text(os.environ.get("OMP_NUM_THREADS", "unset"))
if part == "c":
    raise ValueError("boom in part c")
(flags / f"{part}.started").touch()
# a and b each wait for the other to start (one at a time, this would time out), and for c to have failed
waits = [flags / ("b.started" if part == "a" else "a.started"),
         Path(results_base) / profile / "notebooks" / "01_parted.c.FAILED.html"] if part in "ab" else []
t0 = time.monotonic()
while not all(w.exists() for w in waits):
    assert time.monotonic() - t0 < 60, "the other parts never ran alongside"
    time.sleep(0.1)
time.sleep(2 if waits else 0)  # the runner has heard of c's failure before a slot frees
out = Outputs("01_parted." + part, profile, base=results_base)
out.cells([Cell("3.4", "Ours (Sparse, Skeleton)" if part == "a" else "Ours (Dense, Skeleton)", "Accuracy", 50.0,
                "result", "%", "synthetic")])
"""


@pytest.mark.slow
def test_jobs_at_once_run_side_by_side_with_their_threads_and_a_failure_stops_new_ones(tmp_path, monkeypatch, capsys):
    nbdir = tmp_path / "nbs"
    parts = ("a", "b", "c", "d")
    nb = _parted_notebook(nbdir, AT_ONCE, monkeypatch, parts)
    base = tmp_path / "results"
    root = base / "smoke"
    monkeypatch.delenv("OMP_NUM_THREADS", raising=False)
    monkeypatch.setattr(os, "cpu_count", lambda: 6)
    # the longest by their last run start first: d (the shortest) waits, c fails, so d never starts
    for p, seconds in zip(parts, (40, 50, 30, 20)):
        rg.write_record(rg._make_job(nb, "smoke", root, p, {"part": p}), None, seconds)
    with pytest.raises(rg.NotebookFailed, match=r"01_parted.ipynb \(part c\): cell \d+ raised ValueError: boom in "
                                                r"part c; 1 not started"):
        rg.regenerate("smoke", base=base, notebook_dir=nbdir, progress=False, force=True, workers=3)
    out = capsys.readouterr().out
    assert "3 jobs at once, OMP_NUM_THREADS=2 in each" in out  # cores // workers
    assert out.index("01_parted.b (profile") < out.index("01_parted.a (profile") < out.index("01_parted.c (profile")
    for p in ("a", "b"):
        assert (base / "flags" / f"{p}.threads").read_text() == "2"
        assert json.loads((root / ".state" / f"01_parted.{p}.json").read_text())["fingerprint"]
        assert json.loads((root / "records" / f"01_parted.{p}.json").read_text())["inputs"]
    assert not json.loads((root / ".state" / "01_parted.c.json").read_text())["fingerprint"]  # rerun next time
    assert not (base / "flags" / "d.threads").exists()
    assert "[4/4] 01_parted.d" not in out
    # the caller's thread count is kept; the rest runs, and the report has both parts' cells
    monkeypatch.setenv("OMP_NUM_THREADS", "1")
    _parted_notebook(nbdir, AT_ONCE, monkeypatch, ("a", "b"))
    shutil.rmtree(base / "flags")  # (c's FAILED.html, which a and b wait for, is still there)
    rg.regenerate("smoke", base=base, notebook_dir=nbdir, progress=False, force=True, workers=3)
    assert "2 jobs at once, OMP_NUM_THREADS=1 in each" in capsys.readouterr().out  # no more workers than jobs
    assert (base / "flags" / "a.threads").read_text() == "1"
    report = (root / "REPORT.md").read_text()
    assert "Ours (Sparse, Skeleton)" in report and "Ours (Dense, Skeleton)" in report


POOLING = """
import time
from pathlib import Path
from thesis_lib.outputs import Outputs
flags = Path(results_base) / "flags"
flags.mkdir(parents=True, exist_ok=True)
if part == "pooled":
    # reads what the parts it pools wrote: had it started before they finished, this would fail
    total = sum(int((flags / f"{p}.value").read_text()) for p in ("a", "b"))
    Outputs("01_parted.pooled", profile, base=results_base).table("pooled", ["sum"], [[total]], source="synthetic")
else:
    time.sleep(2)
    (flags / f"{part}.value").write_text("1" if part == "a" else "2")
    Outputs(f"01_parted.{part}", profile, base=results_base).table(part, ["value"], [[1]], source="synthetic")
(flags / f"{part}.runs").write_text(str(int((flags / f"{part}.runs").read_text()) + 1)
                                    if (flags / f"{part}.runs").exists() else "1")
"""


@pytest.mark.slow
def test_a_pooling_part_runs_after_its_parts_and_again_when_one_of_them_reruns(tmp_path, monkeypatch, capsys):
    nbdir = tmp_path / "nbs"
    nb = _parted_notebook(nbdir, POOLING, monkeypatch, ())
    parts = {"a": {"part": "a"}, "b": {"part": "b"}, "pooled": {"part": "pooled", "pool": ["a", "b"]}}
    monkeypatch.setattr(rg, "jobs_for", lambda nb, profile, root: [
        rg._make_job(nb, profile, root, p, dict(params)) for p, params in parts.items()])
    monkeypatch.setattr(rg, "emulated_bf16", lambda: None)
    base = tmp_path / "results"
    root, flags = base / "smoke", base / "flags"

    def runs():
        return {p: int((flags / f"{p}.runs").read_text()) for p in parts if (flags / f"{p}.runs").exists()}

    def dry():
        return {s.name.split(".")[1]: s for s in rg.status("smoke", base=base, notebook_dir=nbdir)}

    # the pooling part comes first by its last wall time (longest first), yet waits for a and b
    for p, seconds in (("a", 10), ("b", 5), ("pooled", 100)):
        rg.write_record(rg._make_job(nb, "smoke", root, p, parts[p]), None, seconds)
    rg.regenerate("smoke", base=base, notebook_dir=nbdir, progress=False, workers=2)
    assert runs() == {"a": 1, "b": 1, "pooled": 1}
    assert "| 3 |" in (root / "tables" / "pooled.md").read_text()
    assert rg.Job(nb, parts["pooled"], (), (), root / "x").after == ("01_parted.a", "01_parted.b")
    assert {k for k in json.loads((root / "records" / "01_parted.pooled.json").read_text())["inputs"]
            if k.startswith("part ")} == {"part 01_parted.a", "part 01_parted.b"}
    assert all(s.state == "current" for s in dry().values())
    # a rerun of a pooled part, forced with the same inputs, makes the pooling part stale, and
    # a plain run then reruns only that one
    rg.regenerate("smoke", only=["01.a"], base=base, notebook_dir=nbdir, progress=False, force=True)
    st = dry()
    assert (st["a"].state, st["b"].state, st["pooled"].state) == ("current", "current", "changed")
    assert st["pooled"].changed == ("part 01_parted.a",)
    capsys.readouterr()
    rg.regenerate("smoke", base=base, notebook_dir=nbdir, progress=False)
    assert runs() == {"a": 2, "b": 1, "pooled": 2}
    assert capsys.readouterr().out.count("unchanged since its last run, skipped") == 2
    # a pooled part that would run makes the pooling part one that would run, and running the
    # pooling part alone is refused: it would pool out-of-date outputs
    (root / ".state" / "01_parted.b.json").write_text(json.dumps({"fingerprint": None}))
    st = dry()
    assert (st["b"].state, st["pooled"].state, st["pooled"].changed) == (
        "interrupted or still running", "changed", ("part 01_parted.b",))
    assert "01_parted.pooled: would run, changed: part 01_parted.b" in st["pooled"].line()
    with pytest.raises(SystemExit, match=r"the parts \['01_parted.b'\] would run, and a part chosen to run "
                                         r"pools their outputs"):
        rg.regenerate("smoke", only=["01.pooled"], base=base, notebook_dir=nbdir, progress=False)
    assert runs() == {"a": 2, "b": 1, "pooled": 2}
    rg.regenerate("smoke", only=["01"], base=base, notebook_dir=nbdir, progress=False)
    assert runs() == {"a": 2, "b": 2, "pooled": 3}
    # what the forced rerun above relies on: two runs never leave the same record, even with the
    # same inputs and the same wall time (two quick runs can share it to the 0.1 s recorded)
    job_a = rg._make_job(nb, "smoke", root, "a", parts["a"])
    first = rg.write_record(job_a, None, 3.0).read_bytes()
    assert rg.write_record(job_a, None, 3.0).read_bytes() != first


def test_only_selects_by_name_or_number(tmp_path):
    for name in ("00_a", "01_b"):
        _notebook(tmp_path / f"{name}.ipynb", "pass")
    assert [p.stem for p in rg.notebooks(["01"], tmp_path)] == ["01_b"]
    assert [p.stem for p in rg.notebooks(["00_a"], tmp_path)] == ["00_a"]
    with pytest.raises(SystemExit, match="unknown notebook"):
        rg.notebooks(["07"], tmp_path)


def test_help_explains_profiles_skipping_html_and_the_data_check(capsys):
    from thesis_lib.__main__ import main

    with pytest.raises(SystemExit):
        main(["regenerate", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    for words in ("smoke CI", "thesis the thesis protocol", "require_real", "before any notebook runs",
                  "skipped when", "SHA256SUMS", "--force", "NN_name.html", "interrupted run is always rerun",
                  "--jobs N runs up to N parts side by side", "else cores // N"):
        assert words in text, words


# -- the data check -------------------------------------------------------------------------------
def test_thesis_profile_without_data_fails_at_once_naming_every_missing_folder(tmp_path, capsys):
    from thesis_lib.__main__ import main

    empty = tmp_path / "data"
    empty.mkdir()
    t0 = time.perf_counter()
    with pytest.raises(rg.DataMissing) as e:
        rg.regenerate("thesis", base=tmp_path / "r", data_root=str(empty), progress=False)
    assert time.perf_counter() - t0 < 5
    msg = str(e.value)
    for name in ("utd_mhad", "ntu_rgbd", "pku_mmd", "simitate"):
        assert f"{empty.resolve()}/{name}: should contain {config.DATA_FOLDERS[name]}" in msg
    assert "06_simitate" in msg.split("/simitate:")[1].splitlines()[0], "says which notebook needs it"
    assert "basic_motions" not in msg, "optional folders (BasicMotions ships in aeon) are not required"
    assert not (tmp_path / "r" / "thesis" / "notebooks").exists(), "nothing ran"
    # The command line says the same and exits 2; smoke and default run on stand-ins instead.
    assert main(["regenerate", "--profile", "thesis", "--only", "06", "--data-root", str(empty),
                 "--results-base", str(tmp_path / "r")]) == 2
    assert f"{empty.resolve()}/simitate: should contain" in capsys.readouterr().err
    jobs = [j for nb in rg.notebooks() for j in rg.jobs_for(nb, "default", tmp_path / "r")]
    rg.check_data(jobs, empty.resolve())
    with pytest.raises(rg.DataMissing, match="--data-root .*/nowhere: no such folder"):
        rg.regenerate("smoke", base=tmp_path / "r", data_root=str(tmp_path / "nowhere"))


# -- what a run depends on --------------------------------------------------------------------------
def test_fingerprint_follows_the_resolved_data_root_and_the_data_files(tmp_path):
    nb = tmp_path / "01_x.ipynb"
    _notebook(nb, "pass")
    results = tmp_path / "results"
    (results / "manifest").mkdir(parents=True)
    (results / "manifest" / "01_x.json").write_text(json.dumps({"modules": []}))
    job = rg.Job(nb, {}, ("utd_mhad",), ("utd_mhad", "aril"), results / ".state" / "01_x.json")
    a, b = tmp_path / "a", tmp_path / "b"
    a.mkdir(), b.mkdir()

    def fp(root):
        return rg.fingerprint(job, "smoke", results, root)

    seen = [fp(a)]
    assert rg.fingerprint(job, "smoke", results, config.data_root(str(tmp_path / "a" / ".." / "a"))) == seen[0]
    assert fp(b) != seen[0], "another data root (THESIS_DATA_ROOT changed) reruns"
    (a / "utd_mhad").mkdir()
    (a / "utd_mhad" / "x.mat").write_bytes(b"12")
    seen.append(fp(a))  # a dataset added
    (a / "utd_mhad" / "x.mat").write_bytes(b"123")
    seen.append(fp(a))  # a file changed size (no SHA256SUMS)
    (a / "utd_mhad" / "sub").mkdir()
    (a / "utd_mhad" / "sub" / "y.mat").write_bytes(b"1")
    seen.append(fp(a))  # a file added deeper down
    (a / "utd_mhad" / "SHA256SUMS").write_text("aa  x.mat\n")
    seen.append(fp(a))  # a checksum list: it identifies the data
    (a / "utd_mhad" / "sub" / "y.mat").write_bytes(b"22")
    assert fp(a) == seen[-1], "with SHA256SUMS, the list is the identity"
    (a / "utd_mhad" / "SHA256SUMS").write_text("bb  x.mat\n")
    seen.append(fp(a))
    (a / "aril").mkdir()
    seen.append(fp(a))  # an optional dataset appeared
    (a / "pku_mmd").mkdir()
    assert fp(a) == seen[-1], "a folder the notebook does not read changes nothing"
    assert len(set(seen)) == len(seen), seen
    job.nb.write_text(job.nb.read_text() + " ")
    assert fp(a) != seen[-1]


def test_fingerprint_follows_parameter_values_per_part_and_not_where_the_notebook_lies(tmp_path):
    results = tmp_path / "results"
    (results / "manifest").mkdir(parents=True)
    jobs = rg.jobs_for(rg.NOTEBOOK_DIR / "05_detr_segmentation.ipynb", "default", results)
    for job in jobs:
        (results / "manifest" / f"{job.name}.json").write_text(json.dumps({"modules": ["thesis_lib/config.py"]}))
    a, b, *_ = jobs

    def fp(job):
        return rg.fingerprint(job, "default", results, None)

    before = fp(a)
    b.params["epochs"] += 1
    assert fp(a) == before, "another part's parameters do not touch this part's record"
    a.params["epochs"] += 1
    assert fp(a) != before, "a parameter value does"
    # a notebook promoted from staged/ to notebooks/ (same bytes) keeps its record; edited, it does not
    for folder in ("staged", "promoted"):
        (tmp_path / folder).mkdir()
        (tmp_path / folder / a.nb.name).write_bytes(a.nb.read_bytes())
    moved = [dataclasses.replace(a, nb=tmp_path / f / a.nb.name) for f in ("staged", "promoted")]
    assert fp(moved[0]) == fp(moved[1]) == fp(a)
    moved[1].nb.write_bytes(a.nb.read_bytes() + b" ")
    assert fp(moved[1]) != fp(a)


def test_runner_reruns_when_the_data_root_changes(tmp_path, monkeypatch, capsys):
    nbdir = tmp_path / "nbs"
    nbdir.mkdir()
    _notebook(nbdir / "01_good.ipynb", GOOD)
    base = tmp_path / "results"
    for d in ("a", "b"):
        (tmp_path / d).mkdir()
    monkeypatch.setenv(config.DATA_ROOT_ENV, str(tmp_path / "a"))
    rg.regenerate("smoke", base=base, notebook_dir=nbdir, progress=False)
    executed = nbformat.read(str(base / "smoke" / "notebooks" / "01_good.ipynb"), as_version=4)
    assert executed.metadata["thesis_lib"]["parameters"]["data_root"] == "../a"  # relative to the notebook's folder
    capsys.readouterr()
    monkeypatch.setenv(config.DATA_ROOT_ENV, str(tmp_path / "b"))
    rg.regenerate("smoke", base=base, notebook_dir=nbdir, progress=False)
    assert "01_good: done" in capsys.readouterr().out


# -- progress, figures, the HTML copy ---------------------------------------------------------------
CHATTY = """
import matplotlib, matplotlib.pyplot as plt
from thesis_lib import progress
print("backend", matplotlib.get_backend())
progress.terminal("hello from the kernel")
for row in progress.steps(["r1", "r2"], "Table 9.9"):
    pass
fig, ax = plt.subplots()
ax.plot([0, 1], [1, 0])
plt.show()
"""


@pytest.mark.slow
def test_progress_reaches_the_runner_not_the_notebook_and_figures_are_inline(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("MPLBACKEND", "Agg")  # as .ci/run exports it
    nbdir = tmp_path / "nbs"
    nbdir.mkdir()
    _notebook(nbdir / "01_chatty.ipynb", CHATTY)
    rg.regenerate("smoke", base=tmp_path, notebook_dir=nbdir, progress=False)
    out = capsys.readouterr().out
    assert "hello from the kernel" in out
    assert "Table 9.9 [2/2] r2 ... elapsed" in out and "Table 9.9 [2/2] done in" in out
    assert "01_chatty: done in" in out and "; elapsed" in out
    executed = nbformat.read(str(tmp_path / "smoke" / "notebooks" / "01_chatty.ipynb"), as_version=4)
    outputs = executed.cells[-1].outputs
    text = "".join(o.get("text", "") for o in outputs)
    assert "backend inline" in text or "matplotlib_inline" in text, text
    assert "hello from the kernel" not in text and "Table 9.9" not in text, "the notebook stays quiet"
    assert any("image/png" in o.get("data", {}) for o in outputs), "the figure is inline"
    html = (tmp_path / "smoke" / "notebooks" / "01_chatty.html").read_text()
    assert html.startswith("<!DOCTYPE html>") and "data:image/png;base64" in html
    assert __import__("os").environ["MPLBACKEND"] == "Agg", "the caller's environment is restored"


# -- interrupted runs -----------------------------------------------------------------------------
SLOW = """
import os, time
from pathlib import Path
from thesis_lib.outputs import Outputs
here = Path({here!r})
out = Outputs("01_slow", profile, base=results_base)
out.table("run", ["run"], [[(here / "run").read_text()]], source="synthetic")
(here / "started").write_text(str(os.getpid()))
if (here / "hang").exists():
    time.sleep(120)
"""


def _gone(pid: int, seconds: float) -> bool:
    deadline = time.time() + seconds
    while time.time() < deadline:
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return True
        time.sleep(0.2)
    return False


@pytest.mark.slow
def test_a_run_killed_during_a_notebook_is_rerun_and_completes(tmp_path, capsys):
    nbdir, base = tmp_path / "nbs", tmp_path / "results"
    nbdir.mkdir()
    _notebook(nbdir / "01_slow.ipynb", SLOW.format(here=str(tmp_path)))
    (tmp_path / "run").write_text("1")
    rg.regenerate("smoke", base=base, notebook_dir=nbdir, progress=False)
    root = base / "smoke"
    table = root / "tables" / "run.csv"
    assert "1" in table.read_text()
    # A forced rerun, killed (with its kernel's parent) while the notebook runs.
    (tmp_path / "run").write_text("2")
    (tmp_path / "hang").touch()
    (tmp_path / "started").unlink()
    code = (f"from thesis_lib.regenerate import regenerate; regenerate('smoke', base={str(base)!r}, "
            f"notebook_dir=__import__('pathlib').Path({str(nbdir)!r}), force=True, progress=False)")
    proc = subprocess.Popen([sys.executable, "-c", code], start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.time() + 60
        while not (tmp_path / "started").exists() and time.time() < deadline and proc.poll() is None:
            time.sleep(0.2)
        assert (tmp_path / "started").exists(), "the notebook never started"
    finally:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    kernel = int((tmp_path / "started").read_text())
    if not _gone(kernel, 10):  # ipykernel exits when its parent dies; make sure of it
        os.kill(kernel, signal.SIGKILL)
        pytest.fail("the kernel outlived the killed runner")
    assert json.loads((root / ".state" / "01_slow.json").read_text())["fingerprint"] is None
    assert (root / "notebooks" / ".running.01_slow.ipynb").exists()  # papermill's partial record
    assert "2" in table.read_text(), "the killed run had begun writing"
    # The next plain run must not take the killed one (or the one before it) as complete.
    (tmp_path / "hang").unlink()
    (tmp_path / "run").write_text("3")
    capsys.readouterr()
    rg.regenerate("smoke", base=base, notebook_dir=nbdir, progress=False)
    assert "01_slow: done" in capsys.readouterr().out
    assert "3" in table.read_text()
    assert not (root / "notebooks" / ".running.01_slow.ipynb").exists()
    assert json.loads((root / ".state" / "01_slow.json").read_text())["fingerprint"]


CACHE_BUILD = """
import os, sys, time
sys.path.insert(0, {helpers!r})
from helpers import ntu_skeleton
from thesis_lib.representations.cache import RepresentationCache


class Lazy:  # sample 7 hangs when asked to: the build is killed in the middle of shard 2
    def __len__(self):
        return 9

    def __getitem__(self, i):
        if i == 7 and os.environ.get("HANG"):
            open({started!r}, "w").close()
            time.sleep(120)
        return ntu_skeleton(frames=20 + i, persons=1, seed=i, label=i % 3)


RepresentationCache({root!r}).build(Lazy(), "dense", {{}}, "lazy/9", workers=1, progress=False, shard_size=3)
"""


@pytest.mark.slow
def test_a_killed_cache_build_leaves_no_entry_a_later_run_would_use(tmp_path):
    import numpy as np

    from thesis_lib.representations import render
    from thesis_lib.representations.cache import RepresentationCache

    script = tmp_path / "build.py"
    script.write_text(CACHE_BUILD.format(helpers=str(config.REPO_ROOT / "tests" / "representations"),
                                         started=str(tmp_path / "started"), root=str(tmp_path / "cache")))
    proc = subprocess.Popen([sys.executable, str(script)], env={**os.environ, "HANG": "1"}, start_new_session=True)
    try:
        deadline = time.time() + 60
        while not (tmp_path / "started").exists() and time.time() < deadline and proc.poll() is None:
            time.sleep(0.1)
        assert (tmp_path / "started").exists(), "the build never reached sample 7"
    finally:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    cache = RepresentationCache(tmp_path / "cache")
    assert cache.get("dense", {}, "lazy/9") is None, "an interrupted build is not an entry"
    (folder,) = (tmp_path / "cache" / "dense").iterdir()
    assert sorted(p.name for p in folder.glob("shard*")) == [
        "shard3_00000.bin", "shard3_00000.npz", "shard3_00001.bin", "shard3_00001.npz"]
    assert list(folder.glob(".shard3_00002.bin.*.tmp")), "killed while writing shard 2's temporary file"
    kept = (folder / "shard3_00000.bin").stat().st_mtime_ns
    subprocess.run([sys.executable, str(script)], check=True, timeout=120)  # the rerun resumes
    entry = cache.get("dense", {}, "lazy/9")
    assert entry is not None and len(entry) == 9
    assert (folder / "shard3_00000.bin").stat().st_mtime_ns == kept, "finished shards are kept"
    import importlib.util

    spec = importlib.util.spec_from_file_location("helpers", config.REPO_ROOT / "tests" / "representations" / "helpers.py")
    helpers = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(helpers)
    for i in range(9):
        expected = render("dense", helpers.ntu_skeleton(frames=20 + i, persons=1, seed=i, label=i % 3))
        assert np.array_equal(entry[i], expected), i


# -- no network, determinism ----------------------------------------------------------------------
NETGUARD = '''
"""Loaded by every Python process of the test (the kernel too): refuse and record any connection
that leaves the machine; ZMQ between runner and kernel stays on 127.0.0.1."""
import os, socket

_LOG = os.environ["NETGUARD_LOG"]
with open(_LOG + ".loaded", "a") as f:  # proof that the guard is active in this process
    f.write(f"{os.getpid()}\\n")
_LOCAL = ("localhost", "127.0.0.1", "::1", "0.0.0.0", "", None)


def _refuse(what):
    with open(_LOG, "a") as f:
        f.write(f"{os.getpid()} {what}\\n")
    raise OSError(f"network access blocked in this test: {what}")


def _local(host):
    return host in _LOCAL or str(host).startswith("127.")


_connect, _connect_ex, _getaddrinfo = socket.socket.connect, socket.socket.connect_ex, socket.getaddrinfo


def connect(self, address):
    if self.family in (socket.AF_INET, socket.AF_INET6) and not _local(address[0]):
        _refuse(f"connect {address!r}")
    return _connect(self, address)


def connect_ex(self, address):
    if self.family in (socket.AF_INET, socket.AF_INET6) and not _local(address[0]):
        _refuse(f"connect_ex {address!r}")
    return _connect_ex(self, address)


def getaddrinfo(host, *args, **kwargs):
    if not _local(host if not isinstance(host, bytes) else host.decode()):
        _refuse(f"getaddrinfo {host!r}")
    return _getaddrinfo(host, *args, **kwargs)


socket.socket.connect, socket.socket.connect_ex, socket.getaddrinfo = connect, connect_ex, getaddrinfo
'''


@pytest.mark.slow
@pytest.mark.notebook
def test_a_smoke_notebook_runs_offline_and_twice_gives_identical_tables(tmp_path, monkeypatch):
    guard, log = tmp_path / "guard", tmp_path / "network.log"
    guard.mkdir()
    (guard / "sitecustomize.py").write_text(NETGUARD)
    log.write_text("")
    monkeypatch.setenv("NETGUARD_LOG", str(log))
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join(filter(None, [str(guard), os.environ.get("PYTHONPATH")])))
    probe = subprocess.run([sys.executable, "-c", "import socket; socket.create_connection(('192.0.2.1', 80), 1)"],
                           capture_output=True, text=True)
    assert probe.returncode != 0 and "network access blocked" in probe.stderr, "the guard works"
    log.write_text("")
    bases = [tmp_path / "a", tmp_path / "b"]
    for base in bases:
        rg.regenerate("smoke", only=["06"], base=base, force=True, progress=False)
    assert log.read_text() == "", f"network access at run time:\n{log.read_text()}"
    assert len(set(Path(f"{log}.loaded").read_text().split())) >= 3, "the guard ran in the probe and both kernels"
    a, b = (base / "smoke" for base in bases)
    tables = sorted(p.relative_to(a) for p in (a / "tables").rglob("*") if p.is_file())
    assert tables, "the notebook wrote tables"
    assert tables == sorted(p.relative_to(b) for p in (b / "tables").rglob("*") if p.is_file())
    differ = [str(t) for t in tables if (a / t).read_bytes() != (b / t).read_bytes()]
    assert not differ, f"same seed, different bytes: {differ}"
    assert (a / "REPORT.md").read_bytes() == (b / "REPORT.md").read_bytes()


def test_dry_run_status_says_what_would_run_and_which_inputs_changed(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(rg, "emulated_bf16", lambda: None)  # the listing alone, on any CPU
    nb = tmp_path / "01_x.ipynb"
    _notebook(nb, "pass")
    results = tmp_path / "results"
    (results / "manifest").mkdir(parents=True)
    job = rg.Job(nb, {"epochs": 3}, (), (), results / ".state" / "01_x.json")
    assert rg.job_status(job, "smoke", results, None).state == "never run"
    (results / "manifest" / "01_x.json").write_text(json.dumps({"modules": ["thesis_lib/config.py"]}))
    job.state.parent.mkdir(parents=True)

    def record(**extra):
        job.state.write_text(json.dumps({"fingerprint": rg.fingerprint(job, "smoke", results, None), "seconds": 65,
                                         "inputs": rg.inputs(job, "smoke", results, None), **extra}))

    record()
    assert rg.job_status(job, "smoke", results, None).line() == "01_x: current"
    job.params["epochs"] = 4
    st = rg.job_status(job, "smoke", results, None)
    assert (st.state, st.changed) == ("changed", ("param epochs",))
    assert st.line() == "01_x: would run, changed: param epochs; last run took 1m05s"
    nb.write_text(nb.read_text() + " ")
    assert rg.job_status(job, "smoke", results, None).changed == ("01_x.ipynb", "param epochs")
    record(inputs=None)  # a record written before per-input digests: stale or not, but no details
    assert rg.job_status(job, "smoke", results, None).state == "current"
    job.params["epochs"] = 5
    st = rg.job_status(job, "smoke", results, None)
    assert st.state == "changed" and st.changed == () and "predates" in st.line()
    job.state.write_text(json.dumps({"fingerprint": None, "seconds": 65}))
    assert rg.job_status(job, "smoke", results, None).state == "interrupted or still running"
    # the committed record decides where a clone has no local one (a fresh clone), whatever the
    # data root's path; the local record, where there is one, still comes first
    rg.write_record(job, rg.inputs(job, "smoke", results, tmp_path / "elsewhere"), 65)
    assert rg.job_status(job, "smoke", results, None).state == "interrupted or still running"
    job.state.unlink()
    st = rg.job_status(job, "smoke", results, tmp_path)
    assert (st.state, st.committed, st.seconds) == ("current", True, 65)
    assert st.line() == "01_x: current (committed record)"
    assert "data root" not in json.loads(job.record.read_text())["inputs"]
    job.params["epochs"] = 6
    st = rg.job_status(job, "smoke", results, tmp_path)
    assert (st.state, st.changed) == ("changed", ("param epochs",))
    # the command line: nothing runs, every chapter notebook is listed
    from thesis_lib.__main__ import main

    assert main(["regenerate", "--dry-run", "--profile", "smoke", "--results-base", str(tmp_path / "none")]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith("00_") and all(": would run, never run" in line for line in out[:-1])
    assert out[-1].startswith(f"{len(out) - 1} of {len(out) - 1} would run")
    assert not (tmp_path / "none").exists()


def test_jobs_in_bf16_are_warned_about_where_the_cpu_only_emulates_it(tmp_path, capsys, monkeypatch):
    import torch

    # asked in a child interpreter; its answer agrees with this one's torch
    native = torch.cuda.is_available() or torch.ops.mkldnn._is_mkldnn_bf16_supported()
    assert rg.emulated_bf16() == (None if native else torch.backends.cpu.get_cpu_capability())
    monkeypatch.setattr(rg, "emulated_bf16", lambda: "AVX2")
    warning = rg.bf16_warning({"03_x.headline": {"precision": "bf16-mixed"}, "02_x": {"precision": None}, "04_x": {}})
    assert warning.startswith("warning: 03_x.headline train under precision bf16-mixed, but this CPU (AVX2)")
    assert "02_x" not in warning and "precision: 32-true" in warning
    monkeypatch.setattr(rg, "emulated_bf16", lambda: None)  # native bf16, or a GPU takes it
    assert rg.bf16_warning({"03_x": {"precision": "bf16-mixed"}}) is None

    def never():
        raise AssertionError("the CPU was asked though no job trains in bf16")

    monkeypatch.setattr(rg, "emulated_bf16", never)
    assert rg.bf16_warning({"02_x": {"precision": "32-true"}, "04_x": {}}) is None
    # the dry run ends with the warning where a job that would run trains in bf16, not where it is current
    from thesis_lib.__main__ import main

    monkeypatch.setattr(rg, "emulated_bf16", lambda: "AVX2")
    monkeypatch.setattr(rg, "status", lambda *a, **k: [
        rg.JobStatus("03_x.a", "never run", params={"precision": "bf16-mixed"}),
        rg.JobStatus("03_x.b", "current", params={"precision": "bf16-mixed"}),
        rg.JobStatus("02_x", "never run", params={"precision": "32-true"})])
    assert main(["regenerate", "--dry-run", "--profile", "smoke"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[-2].startswith("2 of 3 would run")
    assert out[-1].startswith("warning: 03_x.a train under precision bf16-mixed, but this CPU (AVX2)")


def test_parts_that_ran_over_the_default_budget_are_named_longest_first():
    note = rg.over_budget("default", {"02_x.a": 3700.0, "03_x.b": 6500.0, "04_x": 120.0, "05_x": None})
    assert note.startswith("note: 2 part(s) last ran longer than the 1h00m a default part may take: "
                           "03_x.b (1h48m), 02_x.a (1h01m).")
    assert "04_x" not in note and "05_x" not in note
    assert rg.over_budget("default", {"04_x": 3600.0}) is None  # at the budget is within it
    assert rg.over_budget("smoke", {"03_x.b": 6500.0}) is None  # only the default profile has the hour
