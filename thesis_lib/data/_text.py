"""Small helpers shared by the text-format readers: read lines, parse one field, say where it failed.

Every failure becomes a :class:`DatasetFormatError` naming the file, the (one-based) line and
what was expected, so messages look the same across NTU, PKU-MMD and UEA ``.ts`` readers.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .errors import DatasetFormatError


def read_lines(path: str | Path, encoding: str = "ascii") -> list[str]:
    """All lines of a text file (CRLF or LF); raises for unreadable, non-text or empty files."""
    try:
        raw = Path(path).read_bytes()
    except OSError as err:
        raise DatasetFormatError(path, "file", f"cannot read ({err.strerror or err})") from None
    try:
        text = raw.decode(encoding)
    except UnicodeDecodeError as err:
        raise DatasetFormatError(path, f"byte {err.start}", f"not {encoding} text") from None
    if not text.strip():
        raise DatasetFormatError(path, "file", "empty file")
    return text.splitlines()


def line_at(path, lines: list[str], i: int, expected: str) -> str:
    """Line ``i`` (zero-based), or a 'file ends early' error saying what was expected there."""
    if i >= len(lines):
        raise DatasetFormatError(path, f"line {i + 1}", f"file ends early (truncated?): expected {expected}")
    return lines[i]


def int_at(path, lines: list[str], i: int, expected: str) -> int:
    """Parse line ``i`` as one integer."""
    text = line_at(path, lines, i, expected).strip()
    try:
        return int(text)
    except ValueError:
        raise DatasetFormatError(path, f"line {i + 1}", f"expected {expected} (an integer), got {text[:40]!r}") from None


def float_table(path, lines: list[str], line_numbers, n_fields: int, where_of=None) -> np.ndarray:
    """Parse the given lines as a ``len(line_numbers) x n_fields`` float64 table in one numpy call.

    The fast path joins the lines and converts all tokens at once; only when that fails are the
    lines scanned one by one, to report the first bad line (``where_of(k)`` may add context,
    e.g. the frame, to the one-based line number).
    """
    sel = [lines[k] for k in line_numbers]
    tokens = " ".join(sel).split()
    try:
        if len(tokens) != n_fields * len(sel):
            raise ValueError("field count")
        values = np.array(tokens, dtype=np.float64)
    except ValueError:
        _locate_bad_line(path, sel, line_numbers, n_fields, where_of)
        raise  # unreachable: _locate_bad_line raises
    return values.reshape(len(sel), n_fields)


def _locate_bad_line(path, sel, line_numbers, n_fields, where_of) -> None:
    for k, line in zip(line_numbers, sel):
        where = f"line {k + 1}" + (f" ({where_of(k)})" if where_of else "")
        fields = line.split()
        if len(fields) != n_fields:
            raise DatasetFormatError(path, where, f"expected {n_fields} fields, got {len(fields)}")
        for j, token in enumerate(fields):
            try:
                float(token)
            except ValueError:
                raise DatasetFormatError(path, where, f"field {j + 1} is not a number: {token[:40]!r}") from None
    raise DatasetFormatError(path, "file", "could not parse the numeric table")
