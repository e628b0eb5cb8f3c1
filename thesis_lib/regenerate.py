"""Regenerate the results of a profile: execute every notebook with papermill, then compare.

``python -m thesis_lib regenerate --profile default`` runs ``notebooks/*.ipynb`` in order with
parameters from ``params/<profile>/<notebook>.yaml`` (plus ``profile``, ``results_base`` and,
where given, ``data_root``), writes the executed notebooks to ``results/<profile>/notebooks/``
and finally ``results/<profile>/REPORT.md`` through :mod:`thesis_lib.thesis.compare`.

A notebook is skipped when nothing it depends on changed since its last successful run: its
source, its parameters, the data root and the thesis_lib files it imported (recorded by
:class:`thesis_lib.outputs.Outputs` in its manifest). ``--force`` runs it anyway.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
import time
from pathlib import Path

from .config import REPO_ROOT, check_profile, git_revision, load_params, params_path, results_dir
from .outputs import atomic_write_bytes

NOTEBOOK_DIR = REPO_ROOT / "notebooks"
KERNEL = "python3"


class NotebookFailed(RuntimeError):
    """A notebook cell raised; the message names the notebook and the cell."""


def notebooks(only: list[str] | None = None, directory: Path = NOTEBOOK_DIR) -> list[Path]:
    """The chapter notebooks ``NN_name.ipynb`` in order, or those named in ``only``."""
    found = sorted(Path(directory).glob("[0-9][0-9]_*.ipynb"))
    if only:
        wanted = set(only)
        selected = [p for p in found if p.stem in wanted or p.stem.split("_", 1)[0] in wanted]
        unknown = wanted - {p.stem for p in selected} - {p.stem.split("_", 1)[0] for p in selected}
        if unknown:
            raise SystemExit(f"unknown notebook(s) {sorted(unknown)}; available: {[p.stem for p in found]}")
        return selected
    return found


def _sha(*paths: Path, extra: str = "") -> str:
    h = hashlib.sha256(extra.encode())
    for p in paths:
        h.update(p.as_posix().encode())
        h.update(p.read_bytes() if p.exists() else b"<missing>")
    return h.hexdigest()


def fingerprint(nb: Path, profile: str, root: Path, data_root: str | None) -> str | None:
    """Hash of everything the last run of ``nb`` depended on, or None if it never completed."""
    manifest = root / "manifest" / f"{nb.stem}.json"
    if not manifest.exists():
        return None
    modules = json.loads(manifest.read_text()).get("modules", [])
    files = [nb, params_path(profile, nb.stem), REPO_ROOT / "environment.txt"] + [REPO_ROOT / m for m in modules]
    return _sha(*files, extra=f"{profile}|{data_root}")


def execute(nb: Path, profile: str, base: Path | None, data_root: str | None, progress: bool) -> Path:
    import papermill as pm

    root = results_dir(profile, base)
    params = dict(load_params(profile, nb.stem))
    params.update(profile=profile, results_base=str(base) if base else None)
    if data_root is not None:
        params["data_root"] = data_root
    out = root / "notebooks" / nb.name
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(f".running.{out.name}")
    failed = out.with_name(f"{nb.stem}.FAILED.ipynb")
    try:
        pm.execute_notebook(str(nb), str(tmp), parameters=params, kernel_name=KERNEL, language="python",
                            cwd=str(nb.parent), progress_bar=progress, log_output=False)
    except pm.PapermillExecutionError as e:
        tmp.replace(failed)
        raise NotebookFailed(f"{nb.name}: cell {e.exec_count} raised {e.ename}: {e.evalue}") from None
    # Provenance of the executed notebook, next to papermill's own parameters record.
    import nbformat

    executed = nbformat.read(str(tmp), as_version=4)
    executed.metadata["thesis_lib"] = {"profile": profile, "revision": git_revision(), "parameters": params}
    nbformat.write(executed, str(tmp))
    tmp.replace(out)
    if failed.exists():
        failed.unlink()
    return out


def regenerate(profile: str, only: list[str] | None = None, base: str | Path | None = None,
               data_root: str | None = None, force: bool = False, progress: bool = True,
               notebook_dir: Path = NOTEBOOK_DIR) -> Path:
    """Run the notebooks of ``profile`` and write the comparison report; returns REPORT.md's path."""
    from .thesis.compare import compare

    check_profile(profile)
    base = Path(base).resolve() if base else None
    root = results_dir(profile, base)
    state_dir = root / ".state"
    selected = notebooks(only, notebook_dir)
    timings = {}
    for i, nb in enumerate(selected, 1):
        state = state_dir / f"{nb.stem}.json"
        previous = json.loads(state.read_text()).get("fingerprint") if state.exists() else None
        if not force and previous and previous == fingerprint(nb, profile, root, data_root):
            print(f"[{i}/{len(selected)}] {nb.stem}: unchanged since its last run, skipped", flush=True)
            continue
        print(f"[{i}/{len(selected)}] {nb.stem} (profile {profile}) ...", flush=True)
        t0 = time.perf_counter()
        execute(nb, profile, base, data_root, progress)
        timings[nb.stem] = round(time.perf_counter() - t0, 1)
        print(f"[{i}/{len(selected)}] {nb.stem}: done in {timings[nb.stem]:.0f} s", flush=True)
        fp = fingerprint(nb, profile, root, data_root)
        atomic_write_bytes(state, json.dumps({"fingerprint": fp, "seconds": timings[nb.stem]}).encode())
    report = compare(profile, base=base)
    print(f"report: {report}", flush=True)
    return report


def configure(parser: argparse.ArgumentParser) -> None:
    parser.description = __doc__.split("\n\n")[0] + (
        " Executed notebooks, tables, figures and REPORT.md go to results/<profile>/.")
    parser.add_argument("--profile", default="default", choices=["smoke", "default", "thesis"],
                        help="smoke: CI-sized, minutes on a CPU; default: the README's laptop run; "
                             "thesis: the thesis protocol on real data (GPU)")
    parser.add_argument("--only", nargs="+", metavar="NAME",
                        help="notebooks to run, by name (02_cnn_action_recognition) or number (02)")
    parser.add_argument("--results-base", default=None, help="write results/<profile>/ under this folder")
    parser.add_argument("--data-root", default=None,
                        help="folder with the real datasets (default: $THESIS_DATA_ROOT or ../shared/data)")
    parser.add_argument("--force", action="store_true", help="run notebooks even if unchanged")
    parser.add_argument("--no-progress", action="store_true", help="no per-cell progress bar")


def run(args: argparse.Namespace) -> int:
    try:
        regenerate(args.profile, args.only, args.results_base, args.data_root, args.force, not args.no_progress)
    except NotebookFailed as e:
        print(f"regenerate failed: {e}", file=sys.stderr)
        return 1
    return 0
