import numpy as np
import pytest

from thesis_lib.experiments.selection import one_standard_error_choice, paired_gap


def test_paired_gap_is_the_mean_and_standard_error_of_the_differences():
    gap, se = paired_gap([0.7, 0.8, 0.9], [0.6, 0.8, 0.7])
    d = np.array([0.1, 0.0, 0.2])
    assert gap == pytest.approx(d.mean()) and se == pytest.approx(d.std(ddof=1) / np.sqrt(3))
    assert paired_gap([0.5], [0.4]) == pytest.approx((0.1, 0.0))
    with pytest.raises(ValueError, match="same draws"):
        paired_gap([0.5, 0.6], [0.5])


def test_one_standard_error_choice_prefers_the_first_listed_within_the_noise():
    # notebook 04's six-draw probe (scripts/probe_one_shot_recipe.py): ResNet-18 32 px, listed first,
    # against Lite0 64 px, +0.6 +- 3.2 pp: a tie, so the first listed stands although its mean is lower
    resnet = [65.2, 65.0, 62.1, 75.0, 82.3, 66.1]
    lite0 = [66.0, 72.0, 71.4, 65.3, 74.6, 70.2]
    assert np.mean(lite0) > np.mean(resnet) and one_standard_error_choice([resnet, lite0]) == 0
    # its first three draws alone: Lite0 +5.7 +- 2.6 pp ahead, beyond one standard error
    assert one_standard_error_choice([resnet[:3], lite0[:3]]) == 1
    # a candidate far below the best is never chosen, whatever its place in the list
    assert one_standard_error_choice([[10, 12, 11, 10, 12, 11], resnet, lite0]) == 1
    with pytest.raises(ValueError):
        one_standard_error_choice([])
