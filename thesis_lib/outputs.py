"""Where a notebook writes its results, each with its provenance.

A notebook opens one ``Outputs`` for its run and writes through it:

* ``rows(table_id, [...])`` regenerated cells of a thesis table in long format
  (table, row, column, value, std, source, seeds), collected later by ``thesis.compare``;
* ``table(name, header, rows)`` any other table, as CSV and a Markdown twin;
* ``figure(fig, name)`` a matplotlib figure or an image array, as PNG with provenance text chunks.

Every file is listed in ``results/<profile>/manifest/<notebook>.json`` with the profile,
the data source (``real`` or ``synthetic``) and the git revision.
"""

from __future__ import annotations

import csv
import datetime as _dt
import json
import os
import tempfile
from pathlib import Path
from typing import Any, Iterable, Sequence

import numpy as np

from .config import REPO_ROOT, check_profile, git_revision, results_dir

SOURCES = ("real", "synthetic")
LONG_COLUMNS = ("table", "row", "column", "value", "std", "source", "seeds", "profile", "revision", "notebook")


def atomic_write_bytes(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` via a temporary file and rename, so readers never see half a file."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def markdown_table(header: Sequence[str], rows: Iterable[Sequence[Any]]) -> str:
    def fmt(x):
        if x is None or (isinstance(x, float) and np.isnan(x)):
            return ""
        if isinstance(x, float):
            return f"{x:.4g}"
        return str(x).replace("|", "\\|")

    lines = ["| " + " | ".join(map(str, header)) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(fmt(x) for x in row) + " |" for row in rows]
    return "\n".join(lines) + "\n"


def _csv_text(header: Sequence[str], rows: Iterable[Sequence[Any]]) -> str:
    import io

    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    for row in rows:
        w.writerow(["" if x is None else x for x in row])
    return buf.getvalue()


class Outputs:
    """The results of one notebook run under ``results/<profile>/``."""

    def __init__(self, notebook: str, profile: str, base: str | Path | None = None):
        self.notebook = notebook
        self.profile = check_profile(profile)
        self.root = results_dir(profile, base)
        self.revision = git_revision()
        # A re-run replaces the previous run's manifest and long-format rows entirely.
        self._manifest: dict[str, dict] = {}
        self._long: list[dict] = []

    # -- provenance --------------------------------------------------------------------------
    def provenance(self, source: str, **extra) -> dict:
        if source not in SOURCES:
            raise ValueError(f"source must be one of {SOURCES}, not {source!r}")
        return {"notebook": self.notebook, "profile": self.profile, "source": source,
                "revision": self.revision, **extra}

    def _register(self, path: Path, prov: dict) -> None:
        rel = path.relative_to(self.root).as_posix()
        self._manifest[rel] = prov
        self._write_manifest()

    def _manifest_path(self) -> Path:
        return self.root / "manifest" / f"{self.notebook}.json"

    def _write_manifest(self) -> None:
        data = {"notebook": self.notebook, "profile": self.profile, "revision": self.revision,
                "modules": loaded_library_files(),
                "outputs": dict(sorted(self._manifest.items()))}
        atomic_write_bytes(self._manifest_path(), (json.dumps(data, indent=1) + "\n").encode())

    # -- writers -----------------------------------------------------------------------------
    def rows(self, table_id: str, cells: Iterable[dict], *, source: str, seeds: int | str = 1) -> None:
        """Regenerated cells of thesis table ``table_id``.

        Each cell is a dict with ``row``, ``column``, ``value`` and optionally ``std`` and
        ``seeds``; row and column names must be those of ``params/thesis_tables.yaml``.
        """
        self.provenance(source)
        for cell in cells:
            self._long.append({"table": str(table_id), "row": cell["row"], "column": cell["column"],
                               "value": float(cell["value"]),
                               "std": None if cell.get("std") is None else float(cell["std"]),
                               "source": source, "seeds": cell.get("seeds", seeds),
                               "profile": self.profile, "revision": self.revision, "notebook": self.notebook})
        path = self.root / "regenerated" / f"{self.notebook}.csv"
        atomic_write_bytes(path, _csv_text(LONG_COLUMNS, ([r[c] for c in LONG_COLUMNS] for r in self._long)).encode())
        self._register(path, self.provenance(source, kind="long-format thesis cells"))

    def table(self, name: str, header: Sequence[str], rows: Sequence[Sequence[Any]], *, source: str,
              caption: str = "") -> Path:
        """Any table: ``tables/<name>.csv`` and ``tables/<name>.md``."""
        prov = self.provenance(source, caption=caption)
        rows = [list(r) for r in rows]
        csv_path = self.root / "tables" / f"{name}.csv"
        atomic_write_bytes(csv_path, _csv_text(header, rows).encode())
        md = f"<!-- {json.dumps(prov)} -->\n"
        if caption:
            md += f"**{caption}** (data: {source}, profile: {self.profile}, revision: {self.revision})\n\n"
        md += markdown_table(header, rows)
        atomic_write_bytes(csv_path.with_suffix(".md"), md.encode())
        self._register(csv_path, prov)
        self._register(csv_path.with_suffix(".md"), prov)
        return csv_path

    def figure(self, fig, name: str, *, source: str, caption: str = "", dpi: int = 120) -> Path:
        """A matplotlib figure or an H x W x 3 uint8 RGB array as ``figures/<name>.png``."""
        import io

        prov = self.provenance(source, caption=caption)
        meta = {"Title": name, "Description": caption, "Software": "thesis_lib",
                "Comment": json.dumps(prov)}
        buf = io.BytesIO()
        if isinstance(fig, np.ndarray):
            import matplotlib.image

            matplotlib.image.imsave(buf, fig, format="png", metadata=meta)
        else:
            fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight", metadata=meta)
        path = self.root / "figures" / f"{name}.png"
        atomic_write_bytes(path, buf.getvalue())
        self._register(path, prov)
        return path

    def json(self, name: str, obj: Any, *, source: str) -> Path:
        """A JSON document (e.g. raw metrics, benchmark figures) under ``json/<name>.json``."""
        prov = self.provenance(source)
        path = self.root / "json" / f"{name}.json"
        atomic_write_bytes(path, (json.dumps({"provenance": prov, "data": obj}, indent=1, default=float) + "\n").encode())
        self._register(path, prov)
        return path


def loaded_library_files() -> list[str]:
    """The thesis_lib source files imported so far (repository-relative).

    Recorded in the manifest so the runner can tell whether a notebook's code changed.
    """
    import sys

    files = set()
    for name, module in list(sys.modules.items()):
        path = getattr(module, "__file__", None)
        if (name == "thesis_lib" or name.startswith("thesis_lib.")) and path:
            try:
                files.add(Path(path).resolve().relative_to(REPO_ROOT).as_posix())
            except ValueError:
                pass
    return sorted(files)


def now_iso() -> str:
    return _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")


__all__ = ["Outputs", "atomic_write_bytes", "markdown_table", "SOURCES", "LONG_COLUMNS", "REPO_ROOT"]
