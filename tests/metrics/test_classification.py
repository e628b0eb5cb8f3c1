import numpy as np
import pytest

from thesis_lib.metrics.classification import (accuracy, classification_metrics, confusion_matrix, macro_f1,
                                               mean_per_class_accuracy, per_class_accuracy, top_k_accuracy)


# An imbalanced example worked by hand: class 0 has 6 samples (5 right), class 1 has 3 (1 right),
# class 2 has 1 (1 right). Accuracy = 7/10; mpcA = (5/6 + 1/3 + 1) / 3 = 13/18.
Y_TRUE = np.array([0, 0, 0, 0, 0, 0, 1, 1, 1, 2])
Y_PRED = np.array([0, 0, 0, 0, 0, 1, 1, 0, 2, 2])


def test_accuracy_and_mpca_by_hand():
    assert accuracy(Y_TRUE, Y_PRED) == pytest.approx(0.7)
    assert mean_per_class_accuracy(Y_TRUE, Y_PRED) == pytest.approx(13 / 18)
    np.testing.assert_allclose(per_class_accuracy(Y_TRUE, Y_PRED), [5 / 6, 1 / 3, 1.0])
    # mpcA differs from accuracy exactly because the classes are imbalanced
    assert mean_per_class_accuracy(Y_TRUE, Y_PRED) != pytest.approx(accuracy(Y_TRUE, Y_PRED))


def test_mpca_ignores_classes_absent_from_labels():
    # class 3 exists in the label space but has no test sample: it must not count as 0 recall
    assert mean_per_class_accuracy(Y_TRUE, Y_PRED, num_classes=4) == pytest.approx(13 / 18)


def test_confusion_matrix_by_hand():
    cm = confusion_matrix(Y_TRUE, Y_PRED, 3)
    np.testing.assert_array_equal(cm, [[5, 1, 0], [1, 1, 1], [0, 0, 1]])
    assert cm.sum() == len(Y_TRUE)
    norm = confusion_matrix(Y_TRUE, Y_PRED, 4, normalize="true")
    np.testing.assert_allclose(norm.sum(axis=1), [1, 1, 1, 0])
    np.testing.assert_allclose(np.diag(norm)[:3], [5 / 6, 1 / 3, 1])


def test_macro_f1_by_hand():
    # class 0: tp 5, fp 1, fn 1 -> 10/12; class 1: tp 1, fp 1, fn 2 -> 2/5; class 2: tp 1, fp 1, fn 0 -> 2/3
    assert macro_f1(Y_TRUE, Y_PRED) == pytest.approx((10 / 12 + 2 / 5 + 2 / 3) / 3)


def test_top_k_by_hand_and_scores_give_argmax():
    scores = np.array([[0.1, 0.5, 0.4],   # true 2: rank 2
                       [0.7, 0.2, 0.1],   # true 0: rank 1
                       [0.6, 0.3, 0.1]])  # true 2: rank 3
    y = np.array([2, 0, 2])
    assert top_k_accuracy(y, scores, 1) == pytest.approx(1 / 3)
    assert top_k_accuracy(y, scores, 2) == pytest.approx(2 / 3)
    assert top_k_accuracy(y, scores, 5) == 1.0  # k >= K
    assert accuracy(y, scores) == top_k_accuracy(y, scores, 1)
    m = classification_metrics(y, scores, top_k=2)
    assert m["accuracy"] == pytest.approx(1 / 3) and m["top2"] == pytest.approx(2 / 3)


def test_agrees_with_torchmetrics_on_random_case():
    torch = pytest.importorskip("torch")
    tm = pytest.importorskip("torchmetrics.functional.classification")
    rng = np.random.default_rng(0)
    y = rng.integers(0, 7, 200)
    s = rng.normal(size=(200, 7)) + np.eye(7)[y]
    t, st = torch.as_tensor(y), torch.as_tensor(s)
    assert accuracy(y, s) == pytest.approx(float(tm.multiclass_accuracy(st, t, 7, average="micro")))
    assert mean_per_class_accuracy(y, s) == pytest.approx(float(tm.multiclass_accuracy(st, t, 7, average="macro")))
    assert top_k_accuracy(y, s, 3) == pytest.approx(float(tm.multiclass_accuracy(st, t, 7, top_k=3, average="micro")))
    assert macro_f1(y, s) == pytest.approx(float(tm.multiclass_f1_score(st, t, 7, average="macro")))
    np.testing.assert_array_equal(confusion_matrix(y, s, 7), tm.multiclass_confusion_matrix(st, t, 7).numpy())


def test_bad_input_raises():
    with pytest.raises(ValueError):
        accuracy([0, 1], [0])
    with pytest.raises(ValueError):
        confusion_matrix([0, 3], [0, 1], num_classes=3)
    with pytest.raises(ValueError):
        accuracy([], [])
