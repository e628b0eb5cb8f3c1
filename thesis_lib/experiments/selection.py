"""Choosing among candidate recipes from paired validation scores (never the test split).

A recipe search scores every candidate on the same held-out draws (or folds). Taking the highest
mean flips on draw noise: on this project's two CPU machines notebook 04's three-draw search ranked
ResNet-18 (random, 32 px) and ImageNet Lite0 (64 px) in opposite orders (70.6 vs 63.0 and 64.1 vs
69.8 %), while six draws gave a paired difference of +0.6 +- 3.2 pp (scripts/probe_one_shot_recipe.py).
The one-standard-error rule (Breiman et al. 1984, *Classification and Regression Trees*; Hastie,
Tibshirani and Friedman, *The Elements of Statistical Learning*, §7.10) takes instead the cheapest
candidate whose mean lies within one standard error of the best, here the standard error of the
paired per-draw differences, so that a lead smaller than the draws' noise does not pick a costlier
recipe. "Cheapest" is the candidates' order as listed (the parameters list them cheapest first),
which, unlike measured seconds, is the same on every machine.
"""
from __future__ import annotations

from typing import Sequence

import numpy as np


def paired_gap(best: Sequence[float], other: Sequence[float]) -> tuple[float, float]:
    """Mean and standard error of ``best - other`` over their paired draws (SE 0 for one draw)."""
    a, b = np.asarray(best, dtype=float), np.asarray(other, dtype=float)
    if a.shape != b.shape or a.ndim != 1 or a.size == 0:
        raise ValueError(f"paired scores need the same draws: got {a.shape} and {b.shape}")
    d = a - b
    se = float(d.std(ddof=1) / np.sqrt(d.size)) if d.size > 1 else 0.0
    return float(d.mean()), se


def one_standard_error_choice(scores: Sequence[Sequence[float]]) -> int:
    """Index of the first listed candidate whose paired gap to the best mean is at most one
    standard error. ``scores[i]`` holds candidate ``i``'s score on each shared draw, in one order.
    With a single draw the standard error is 0 and only exact ties to the best qualify."""
    if not scores:
        raise ValueError("no candidates to choose from")
    means = [float(np.mean(s)) for s in scores]
    top = int(np.argmax(means))  # the first of equal best means
    for i, s in enumerate(scores):
        gap, se = paired_gap(scores[top], s)
        if gap <= se + 1e-12:
            return i
    return top  # unreachable: the best is within 0 of itself


__all__ = ["paired_gap", "one_standard_error_choice"]
