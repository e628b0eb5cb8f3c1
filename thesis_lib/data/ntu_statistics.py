"""NTU RGB+D per-sample statistics: protocol sizes without the raw skeletons.

The lists in ``<data root>/ntu_rgbd/statistics_ctrgcn/{ntu,ntu120}/`` (from the SGN / CTR-GCN
preprocessing) hold one value per line, in the same order across files, for every sample that
has a skeleton (the official missing-skeleton samples are already removed):
``skes_available_name.txt``, ``label.txt``, ``performer.txt``, ``camera.txt``, ``setup.txt``,
``replication.txt``. The final newline is missing in some of them. The split functions of
:mod:`thesis_lib.data.splits` accept this table in place of a sample list.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..config import dataset_dir
from ._text import read_lines
from .errors import DatasetFormatError
from .ntu import NAME_RE

#: statistics folder name per dataset
FOLDERS = {"ntu60": "ntu", "ntu120": "ntu120"}
_FIELDS = ("label", "performer", "camera", "setup", "replication")


@dataclass(frozen=True, eq=False)
class NTUStatistics:
    """One row per sample: ``name`` (str) and int arrays; ``label`` is zero-based (A001 -> 0).

    ``subject`` is the performer id (the P field), named as in :class:`~thesis_lib.data.sample.Sample`.
    """

    dataset: str
    name: np.ndarray
    label: np.ndarray
    subject: np.ndarray
    camera: np.ndarray
    setup: np.ndarray
    replication: np.ndarray
    source: str

    def __len__(self) -> int:
        return len(self.name)

    @property
    def performer(self) -> np.ndarray:
        return self.subject


def _read_column(path: Path) -> list[str]:
    return [s for s in (line.strip() for line in read_lines(path)) if s]


def read_statistics(folder: str | Path, dataset: str | None = None) -> NTUStatistics:
    """Read one statistics folder and check it is consistent.

    Checks: every file has as many rows as the name list; every value is an integer; the name
    matches ``SsssCcccPpppRrrrAaaa``; and label, performer, camera, setup and replication agree
    with the fields of the name. Any violation raises :class:`DatasetFormatError`.
    """
    folder = Path(folder)
    names_path = folder / "skes_available_name.txt"
    names = _read_column(names_path)
    bad = next((i for i, n in enumerate(names) if not NAME_RE.fullmatch(n)), None)
    if bad is not None:
        raise DatasetFormatError(names_path, f"line {bad + 1}", f"not an NTU sample name: {names[bad][:40]!r}")
    name_arr = np.array(names)
    # the name's own fields, vectorised: S at 1:4, C 5:8, P 9:12, R 13:16, A 17:20
    chars = name_arr.view("<U1").reshape(len(names), 20)
    digits = lambda a, b: chars[:, a:b].astype(np.int64) @ np.array([100, 10, 1])  # noqa: E731
    from_name = {"setup": digits(1, 4), "camera": digits(5, 8), "performer": digits(9, 12),
                 "replication": digits(13, 16), "label": digits(17, 20)}
    columns = {}
    for field in _FIELDS:
        path = folder / f"{field}.txt"
        values = _read_column(path)
        if len(values) != len(names):
            raise DatasetFormatError(path, "file", f"{len(values)} rows, but {names_path.name} has {len(names)}")
        try:
            col = np.array(values, dtype=np.int64)
        except ValueError:
            bad = next(i for i, v in enumerate(values) if not v.lstrip("-").isdigit())
            raise DatasetFormatError(path, f"line {bad + 1}", f"not an integer: {values[bad][:40]!r}") from None
        mismatch = np.flatnonzero(col != from_name[field])
        if mismatch.size:
            k = int(mismatch[0])
            raise DatasetFormatError(path, f"line {k + 1}",
                                     f"{field} {col[k]} disagrees with the sample name {names[k]} "
                                     f"({mismatch.size} rows disagree)")
        columns[field] = col
    return NTUStatistics(
        dataset=dataset or ("ntu60" if folder.name == "ntu" else folder.name),
        name=name_arr,
        label=columns["label"] - 1,
        subject=columns["performer"],
        camera=columns["camera"],
        setup=columns["setup"],
        replication=columns["replication"],
        source=str(folder),
    )


def load_statistics(dataset: str = "ntu120", root: str | Path | None = None) -> NTUStatistics:
    """The statistics table of ``"ntu60"`` or ``"ntu120"`` from the data root."""
    if dataset not in FOLDERS:
        raise ValueError(f"dataset must be one of {sorted(FOLDERS)}, not {dataset!r}")
    base = dataset_dir("ntu_rgbd", root)
    if base is None:
        raise FileNotFoundError("ntu_rgbd/ not found under the data root (set THESIS_DATA_ROOT)")
    return read_statistics(base / "statistics_ctrgcn" / FOLDERS[dataset], dataset)
