"""Signal reduction (thesis §3.3.1): low-variance signals are set to zero, not removed.

For a ``T x N`` signal matrix with per-signal standard deviations
:math:`\\sigma_j = \\operatorname{std}_t(s_{t,j})` (population std, ``ddof=0``), the threshold is

.. math:: \\tau = r \\cdot \\max_j \\sigma_j, \\qquad r = 0.2 \\text{ by default},

and :math:`\\text{filter}(s_j) = 1` if :math:`\\sigma_j \\ge \\tau`, else 0. The matrix is multiplied
column-wise by that 0/1 vector, so a reduced signal keeps its index and therefore its colour in the
sparse image (a flat line at the value 0).

Why "maximum standard deviation": §3.3.1 writes "τ was defined as 20% of the maximum value of all
signals" right after defining the filter on σ. We read "value" as the value being thresholded, the
standard deviation, because a threshold on σ in units of the signals' amplitude would depend on
the signals' offset (a standing skeleton 3 m from the camera would never be reduced). The literal
alternative, τ = r · max |s|, is available as ``reference="max_abs_value"`` for ablations.

The thesis suggests applying the reduction to each sensor *before* fusion (§3.3.1), because
differently scaled sensors would otherwise eliminate each other: see :func:`fusion.fuse`.
"""

from __future__ import annotations

import numpy as np

REFERENCES = ("max_std", "max_abs_value")


def threshold(signals: np.ndarray, ratio: float = 0.2, reference: str = "max_std") -> float:
    """τ for a ``T x N`` signal matrix (see the module docstring)."""
    signals = np.asarray(signals, dtype=np.float64)
    if reference == "max_std":
        base = float(np.max(signals.std(axis=0))) if signals.size else 0.0
    elif reference == "max_abs_value":
        base = float(np.max(np.abs(signals))) if signals.size else 0.0
    else:
        raise ValueError(f"reference must be one of {REFERENCES}, not {reference!r}")
    if not 0.0 <= ratio <= 1.0:
        raise ValueError(f"ratio must be in [0, 1], got {ratio}")
    return ratio * base


def keep_mask(signals: np.ndarray, ratio: float = 0.2, reference: str = "max_std") -> np.ndarray:
    """The vector :math:`\\mathbf{c}` of §3.3.1: True for signals with σ ≥ τ."""
    signals = np.asarray(signals, dtype=np.float64)
    sigma = signals.std(axis=0)
    tau = threshold(signals, ratio, reference)
    keep = sigma >= tau
    if tau == 0.0:  # all signals constant: nothing carries information, nothing is reduced
        keep[:] = True
    return keep


def reduce_signals(signals: np.ndarray, ratio: float = 0.2, reference: str = "max_std") -> np.ndarray:
    """:math:`\\mathbf{S}_{\\text{focus}}`: the signals with σ < τ set to zero (same shape)."""
    signals = np.asarray(signals, dtype=np.float64)
    return signals * keep_mask(signals, ratio, reference)[None, :]
