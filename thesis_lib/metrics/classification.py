"""Classification metrics of Chapters 3-5: accuracy, top-k, mpcA, macro F1, confusion matrix.

All functions take integer labels ``y_true`` (N,) and either predicted labels (N,) or scores
(N, K) (logits or probabilities; the arg-max is the prediction). They are plain numpy so the
same code scores a Lightning run, a saved prediction file and a hand-computed example.

* accuracy: fraction of correct predictions (the "Accuracy" of Tables 3.3-3.11);
* top-k accuracy: true class among the k highest scores (Kinetics-400 "Top 5", Table 3.10);
* mean per-class accuracy (mpcA, Tables 3.6 and 3.8): the recall of every class that occurs
  in ``y_true``, averaged with equal weight, so rare classes count as much as frequent ones;
* macro F1: per-class F1 averaged over classes present in ``y_true`` or ``y_pred``;
* confusion matrix: rows are true classes, columns predicted (Figs 3.8-3.15), optionally
  normalised per row.
"""

from __future__ import annotations

import numpy as np


def _labels(y) -> np.ndarray:
    y = np.asarray(y)
    if y.ndim != 1:
        raise ValueError(f"labels must be 1-D, got shape {y.shape}")
    if y.size and not np.issubdtype(y.dtype, np.integer):
        if not np.all(np.equal(np.mod(y, 1), 0)):
            raise ValueError("labels must be integers")
        y = y.astype(np.int64)
    return y.astype(np.int64, copy=False)


def predictions(y_pred_or_scores) -> np.ndarray:
    """Predicted labels from labels (N,) or scores (N, K)."""
    a = np.asarray(y_pred_or_scores)
    if a.ndim == 2:
        return a.argmax(axis=1).astype(np.int64)
    return _labels(a)


def _check(y_true, y_pred) -> tuple[np.ndarray, np.ndarray]:
    t = _labels(y_true)
    p = predictions(y_pred)
    if t.shape != p.shape:
        raise ValueError(f"y_true has {t.shape[0]} samples but predictions {p.shape[0]}")
    if t.size == 0:
        raise ValueError("no samples to score")
    return t, p


def accuracy(y_true, y_pred) -> float:
    """Fraction of samples whose prediction equals the label."""
    t, p = _check(y_true, y_pred)
    return float(np.mean(t == p))


def top_k_accuracy(y_true, scores, k: int = 5) -> float:
    """Fraction of samples whose label is among the ``k`` highest scores.

    Ties at the k-th score are broken by class index (``argsort`` order), as in
    ``torch.topk``; with ``k >= K`` the result is 1.
    """
    t = _labels(y_true)
    s = np.asarray(scores, dtype=np.float64)
    if s.ndim != 2 or s.shape[0] != t.shape[0]:
        raise ValueError(f"scores must be (N, K) with N={t.shape[0]}, got {s.shape}")
    if k < 1:
        raise ValueError("k must be >= 1")
    k = min(k, s.shape[1])
    # stable sort on negated scores: among equal scores the lower class index ranks first
    top = np.argsort(-s, axis=1, kind="stable")[:, :k]
    return float(np.mean(np.any(top == t[:, None], axis=1)))


def confusion_matrix(y_true, y_pred, num_classes: int | None = None, normalize: str | None = None) -> np.ndarray:
    """K x K counts, ``C[i, j]`` = samples of true class i predicted as j.

    ``normalize="true"`` divides each row by its count (rows of absent classes stay zero),
    giving the per-class recall on the diagonal as in the thesis' confusion figures.
    """
    t, p = _check(y_true, y_pred)
    k = int(num_classes if num_classes is not None else max(t.max(), p.max()) + 1)
    if t.min() < 0 or p.min() < 0 or t.max() >= k or p.max() >= k:
        raise ValueError(f"labels outside [0, {k})")
    cm = np.bincount(t * k + p, minlength=k * k).reshape(k, k)
    if normalize is None:
        return cm
    if normalize != "true":
        raise ValueError("normalize must be None or 'true'")
    rows = cm.sum(axis=1, keepdims=True)
    return np.divide(cm, rows, out=np.zeros(cm.shape, dtype=np.float64), where=rows > 0)


def per_class_accuracy(y_true, y_pred, num_classes: int | None = None) -> np.ndarray:
    """Recall of each class; NaN for classes absent from ``y_true``."""
    cm = confusion_matrix(y_true, y_pred, num_classes)
    support = cm.sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(support > 0, np.diag(cm) / np.maximum(support, 1), np.nan)


def mean_per_class_accuracy(y_true, y_pred, num_classes: int | None = None) -> float:
    """mpcA: the unweighted mean of per-class recall over the classes present in ``y_true``."""
    return float(np.nanmean(per_class_accuracy(y_true, y_pred, num_classes)))


def macro_f1(y_true, y_pred, num_classes: int | None = None) -> float:
    """Per-class F1 = 2 TP / (2 TP + FP + FN), averaged over classes seen in labels or predictions."""
    cm = confusion_matrix(y_true, y_pred, num_classes)
    tp = np.diag(cm).astype(np.float64)
    fp = cm.sum(axis=0) - tp
    fn = cm.sum(axis=1) - tp
    seen = (tp + fp + fn) > 0
    return float(np.mean(2 * tp[seen] / (2 * tp[seen] + fp[seen] + fn[seen])))


def classification_metrics(y_true, scores, num_classes: int | None = None, top_k: int = 5) -> dict[str, float]:
    """All scalar metrics of one evaluation: accuracy, top-k, mpcA and macro F1.

    ``scores`` may be (N, K) scores (then ``top{k}`` is included) or (N,) predicted labels.
    """
    s = np.asarray(scores)
    if num_classes is None and s.ndim == 2:
        num_classes = s.shape[1]
    out = {"accuracy": accuracy(y_true, s),
           "mpcA": mean_per_class_accuracy(y_true, s, num_classes),
           "f1_macro": macro_f1(y_true, s, num_classes)}
    if s.ndim == 2:
        out[f"top{top_k}"] = top_k_accuracy(y_true, s, top_k)
    return out


__all__ = ["accuracy", "top_k_accuracy", "confusion_matrix", "per_class_accuracy",
           "mean_per_class_accuracy", "macro_f1", "classification_metrics", "predictions"]
