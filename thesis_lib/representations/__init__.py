"""Signal-to-image representations of the thesis, one module per family, behind one registry.

``render(kind, sample, **params) -> np.ndarray`` dispatches to the representation ``kind``;
every kind returns ``H x W x 3`` uint8 RGB (time along the width) unless documented otherwise
(``dense``/``skeleton_dml`` take ``dtype="float32"`` for the exact [0, 1] image).

==========================  ============================================  ==================
kind                        what (thesis)                                  module
==========================  ============================================  ==================
``sparse``                  Gimme Signals lines, §3.3.1-3.3.3              :mod:`.sparse`
``dense``                   SL-DML joints x frames x xyz, §3.3.4, §5.3.2   :mod:`.dense`
``skeleton_dml``            per-axis blocks over the width, §5.4.2         :mod:`.skeleton_dml`
``tssi``                    Yang et al. 2019, Table 5.10                   :mod:`.related`
``skepxels``                Liu et al. 2019, Table 5.10                    :mod:`.related`
``skelemotion_magnitude``   Caetano et al. 2019, Table 5.10                :mod:`.related`
``skelemotion_orientation`` Caetano et al. 2019, Table 5.10                :mod:`.related`
``skelemotion_fusion``      magnitude above orientation, Table 5.10        :mod:`.related`
``segmentation``            nP/nPM/nRM, p/v/a/A, RGB/grayC/grayJ, §6.3.2   :mod:`.segmentation`
==========================  ============================================  ==================

Signal reduction (:mod:`.reduction`), fusion (:mod:`.fusion`) and image-space augmentation
(:mod:`.augment`) are building blocks used by these; :mod:`.cache` stores rendered datasets.

Code version (used by the cache key): :func:`code_version` hashes the source of the kind's module
and of the shared modules it builds on (``_common``, ``reduction``, ``sparse`` where used). Any
edit to those files (even a comment) gives a new key, so a stale image is never served; the price
is an occasional needless rebuild.
"""

from __future__ import annotations

import hashlib
from functools import lru_cache
from pathlib import Path
from typing import Callable

import numpy as np

from thesis_lib.data.sample import Sample

from . import dense, related, segmentation, skeleton_dml, sparse

#: kind -> (function, modules whose source defines it)
_REGISTRY: dict[str, tuple[Callable[..., np.ndarray], tuple[str, ...]]] = {
    "sparse": (sparse.render, ("sparse", "reduction")),
    "dense": (dense.render, ("dense",)),
    "skeleton_dml": (skeleton_dml.render, ("skeleton_dml", "dense")),
    "tssi": (related.tssi, ("related",)),
    "skepxels": (related.skepxels, ("related",)),
    "skelemotion_magnitude": (related.skelemotion_magnitude, ("related",)),
    "skelemotion_orientation": (related.skelemotion_orientation, ("related",)),
    "skelemotion_fusion": (related.skelemotion_fusion, ("related",)),
    "segmentation": (segmentation.render, ("segmentation", "sparse")),
}

KINDS: tuple[str, ...] = tuple(_REGISTRY)

#: The rows of Table 5.10 and the kind that renders each.
TABLE_5_10_KINDS = {
    "Skepxel [LAM19]": "skepxels",
    "SkeleMotion Orientation [Cae+19]": "skelemotion_orientation",
    "SkeleMotion MagnitudeOrientation [Cae+19]": "skelemotion_fusion",
    "TSSI [Yan+19]": "tssi",
    "Gimme Signals [MTP20a]": "sparse",
    "SkeleMotion Magnitude [Cae+19]": "skelemotion_magnitude",
    "SL-DML": "dense",
    "Skeleton-DML": "skeleton_dml",
}


def _lookup(kind: str):
    try:
        return _REGISTRY[kind]
    except KeyError:
        raise KeyError(f"unknown representation {kind!r}; known: {', '.join(KINDS)}") from None


def render(kind: str, sample: Sample, **params) -> np.ndarray:
    """Render ``sample`` as representation ``kind`` with the kind's keyword ``params``."""
    fn, _ = _lookup(kind)
    return fn(sample, **params)


@lru_cache(maxsize=None)
def code_version(kind: str) -> str:
    """sha256 (16 hex digits) of the source files that define ``kind`` (see the module docstring)."""
    _, modules = _lookup(kind)
    here = Path(__file__).resolve().parent
    h = hashlib.sha256()
    for name in sorted(set(modules) | {"_common"}):
        h.update(name.encode() + b"\0" + (here / f"{name}.py").read_bytes())
    return h.hexdigest()[:16]


__all__ = ["render", "KINDS", "TABLE_5_10_KINDS", "code_version"]
