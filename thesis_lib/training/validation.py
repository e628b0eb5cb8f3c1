"""Validation splits carved from the training split only (model selection never sees the test set).

The thesis selected checkpoints on "validation accuracy" (§3.3.7) but, like the public code,
validated on the test subjects. Here a validation set is carved from the *training* part:

* ``by="group"``: whole training subjects (or setups) are held out, so validation mimics the
  cross-subject/cross-setup test; e.g. UTD-MHAD trains on subjects 1, 3, 5, 7 and with
  ``fraction=0.25`` validates on one of them, chosen by the seed;
* ``by="stratified"``: a per-class random fraction of the training samples, for datasets
  without subject ids (ARIL, Simitate 80/20, Kinetics).
"""

from __future__ import annotations

import numpy as np


def carve_validation(train_idx, labels, *, fraction: float, seed: int, by: str = "stratified",
                     groups=None) -> tuple[np.ndarray, np.ndarray]:
    """Split ``train_idx`` into (fit indices, validation indices); both sorted, disjoint, covering it.

    ``labels`` and ``groups`` are indexed by the dataset index (full length). At least one
    group (or one sample per class with ``by="stratified"`` where a class has >= 2) is held out.
    """
    train_idx = np.asarray(train_idx, dtype=np.int64)
    if not 0.0 < fraction < 1.0:
        raise ValueError("fraction must be in (0, 1)")
    rng = np.random.default_rng(seed)
    if by == "group":
        if groups is None:
            raise ValueError("by='group' needs groups (subject or setup ids)")
        g = np.asarray(groups)[train_idx]
        uniq = np.unique(g)
        if len(uniq) < 2:
            raise ValueError("need at least two training groups to hold one out")
        n_val = min(len(uniq) - 1, max(1, int(round(fraction * len(uniq)))))
        held = rng.choice(uniq, size=n_val, replace=False)
        is_val = np.isin(g, held)
    elif by == "stratified":
        y = np.asarray(labels)[train_idx]
        is_val = np.zeros(len(train_idx), dtype=bool)
        for c in np.unique(y):
            members = np.flatnonzero(y == c)
            if len(members) < 2:
                continue  # a singleton class stays in training
            k = min(len(members) - 1, max(1, int(round(fraction * len(members)))))
            is_val[rng.choice(members, size=k, replace=False)] = True
    else:
        raise ValueError("by must be 'group' or 'stratified'")
    return np.sort(train_idx[~is_val]), np.sort(train_idx[is_val])


__all__ = ["carve_validation"]
