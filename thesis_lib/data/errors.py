"""The one exception type every reader raises for bad input."""

from __future__ import annotations

from pathlib import Path


class DatasetFormatError(ValueError):
    """A data file is truncated, empty or malformed.

    Carries the file, where in it the problem is (a line, a key, a frame) and what is wrong,
    so a loader can report it and go on with the rest of the dataset.
    """

    def __init__(self, path: str | Path, where: str, what: str):
        self.path = str(path)
        self.where = where
        self.what = what
        super().__init__(f"{self.path}: {where}: {what}")
