import numpy as np

from thesis_lib.data.overview import class_counts, overview_of_columns, overview_of_samples
from thesis_lib.data.sample import SIGNAL_AXES, Sample


def _s(label, subject, setup, t):
    return Sample(np.zeros((t, 3)), SIGNAL_AXES, "inertial", label=label, subject=subject, setup=setup)


def test_overview_counts_classes_subjects_setups_and_lengths():
    o = overview_of_samples("x", [_s(0, 1, 1, 10), _s(1, 1, 2, 20), _s(1, 2, 2, 30)])
    assert (o.n_samples, o.n_classes, o.n_subjects, o.n_setups) == (3, 2, 2, 2)
    assert o.length_stats() == {"min": 10, "median": 20.0, "max": 30}


def test_overview_of_columns_and_class_counts():
    o = overview_of_columns("y", label=[0, 0, 2], subject=[5, 6, 6])
    assert (o.n_samples, o.n_classes, o.n_subjects, o.n_setups) == (3, 2, 2, None)
    assert class_counts([0, 0, 2], 4).tolist() == [2, 0, 1, 0]
