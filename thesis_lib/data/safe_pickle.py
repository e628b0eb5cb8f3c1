"""Restricted unpickling: numpy arrays and plain builtins only.

Pickles from outside the project (Simitate baselines, PYSKL annotations) are read through
this, never through a plain ``pickle.load``: anything else a pickle tries to construct is refused.
"""

from __future__ import annotations

import io
import pickle
from pathlib import Path

from .errors import DatasetFormatError

_ALLOWED = {
    ("numpy.core.multiarray", "_reconstruct"),
    ("numpy._core.multiarray", "_reconstruct"),
    ("numpy.core.multiarray", "scalar"),
    ("numpy._core.multiarray", "scalar"),
    ("numpy", "ndarray"),
    ("numpy", "dtype"),
    ("builtins", "set"),
    ("builtins", "frozenset"),
    ("builtins", "slice"),
    ("builtins", "complex"),
    ("collections", "OrderedDict"),
    ("_codecs", "encode"),  # protocol-2 pickles of bytes use it
}


class _RestrictedUnpickler(pickle.Unpickler):
    def find_class(self, module, name):
        if (module, name) in _ALLOWED:
            return super().find_class(module, name)
        raise pickle.UnpicklingError(f"refusing to load {module}.{name}: only numpy arrays and builtins are allowed")


def loads(data: bytes, *, encoding: str = "latin1", path: str | Path = "<bytes>"):
    """Unpickle ``data`` admitting only numpy arrays and builtins; raises DatasetFormatError."""
    try:
        return _RestrictedUnpickler(io.BytesIO(data), encoding=encoding).load()
    except pickle.UnpicklingError as e:
        raise DatasetFormatError(path, "pickle", str(e)) from None
    except (EOFError, ValueError, TypeError, AttributeError, IndexError, KeyError) as e:
        raise DatasetFormatError(path, "pickle", f"truncated or malformed pickle ({type(e).__name__}: {e})") from None


def load(path: str | Path, *, encoding: str = "latin1"):
    """Read a pickle file from disk through the restricted unpickler."""
    path = Path(path)
    return loads(path.read_bytes(), encoding=encoding, path=path)
