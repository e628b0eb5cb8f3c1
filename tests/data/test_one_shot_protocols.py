"""The UTD-MHAD one-shot protocols of Tables 5.3-5.5 on the real file names and on synthetic grids."""

from pathlib import Path

import numpy as np
import pytest

from thesis_lib.data import one_shot, splits


def grid(actions=27, subjects=8, trials=4, missing=()):
    """Metadata of the full aA_sS_tT grid, minus ``missing`` (one-based (a, s, t) triples)."""
    a, s, t = (g.ravel() for g in np.meshgrid(np.arange(1, actions + 1), np.arange(1, subjects + 1),
                                               np.arange(1, trials + 1), indexing="ij"))
    keep = np.array([(int(x), int(y), int(z)) not in missing for x, y, z in zip(a, s, t)])
    return a[keep] - 1, s[keep], t[keep]


@pytest.fixture(scope="module")
def utd(real_dataset):
    """(names, labels, subjects, trials) of the 861 real UTD-MHAD samples, from the inertial file names."""
    names = sorted(p.name for p in (Path(real_dataset("utd_mhad")) / "Inertial").glob("*_inertial.mat"))
    return (names, *one_shot.utd_metadata(names))


# Table 5.3 on the real release (three missing cells: a8_s1_t4, a23_s6_t4, a27_s8_t4):
# K -> (auxiliary samples, queries); 27 - K references.
TABLE_5_3_SIZES = {23: (734, 123), 19: (607, 246), 15: (479, 370), 11: (351, 494), 7: (224, 617), 3: (96, 741)}


def test_real_metadata(utd):
    names, y, s, t = utd
    assert len(names) == 861
    assert np.bincount(y).tolist() == [31 if c in (7, 22, 26) else 32 for c in range(27)]
    assert set(s) == set(range(1, 9)) and set(t) == {1, 2, 3, 4}


@pytest.mark.parametrize("k", one_shot.AUXILIARY_SIZES)
def test_table_5_3_real(utd, k):
    names, y, s, t = utd
    split = one_shot.auxiliary_reduction(y, s, t, k, modality="inertial")
    assert (len(split.auxiliary), len(split.queries)) == TABLE_5_3_SIZES[k]
    assert len(split.references) == 27 - k
    assert split.auxiliary_classes == tuple(range(k)) and split.evaluation_classes == tuple(range(k, 27))
    # nothing of an evaluation class is trained on; every sample is in exactly one part
    assert not np.isin(y[split.auxiliary], split.evaluation_classes).any()
    parts = np.concatenate([split.auxiliary, split.queries, split.references])
    assert len(parts) == len(np.unique(parts)) == 861
    # one reference per class, the first trial of the first subject, in class order
    assert [names[i].split("_inertial")[0] for i in split.references] == [f"a{c + 1}_s1_t1" for c in range(k, 27)]
    split.check(y)


def test_table_5_3_agrees_with_splits_module(utd):
    names, y, s, t = utd
    for k in one_shot.AUXILIARY_SIZES:
        ours, theirs = one_shot.auxiliary_reduction(y, s, t, k), splits.utd_one_shot(names, k)
        assert np.array_equal(ours.auxiliary, theirs.train) and np.array_equal(ours.queries, theirs.test)
        assert np.array_equal(ours.references, theirs.references)


def test_table_5_4_real(utd):
    _, y, s, t = utd
    expected = [  # (auxiliary samples, queries, references, evaluation classes)
        (671, 184, 6, tuple(range(21, 27))),  # 21 wrist -> 6 thigh
        (190, 650, 21, tuple(range(21))),  # 6 thigh -> 21 wrist
        (192, 184, 6, tuple(range(21, 27))),  # 6 wrist (a1..a6) -> 6 thigh
        (190, 186, 6, tuple(range(6))),  # 6 thigh -> 6 wrist (a1..a6)
    ]
    for row, (n_aux, n_q, n_ref, ev) in enumerate(expected):
        split = one_shot.inter_joint_row(y, s, t, row)
        assert (len(split.auxiliary), len(split.queries), len(split.references)) == (n_aux, n_q, n_ref)
        assert split.evaluation_classes == ev
        assert split.auxiliary_modality == split.evaluation_modality == "inertial"
        train_place = one_shot.INTER_JOINT_ROWS[row][2]
        assert set(split.auxiliary_classes) <= set(one_shot.PLACEMENT_CLASSES[train_place])
        assert not set(split.evaluation_classes) & set(one_shot.PLACEMENT_CLASSES[train_place])


def test_inter_joint_seeded_subset():
    y, s, t = grid()
    a = one_shot.inter_joint(y, s, t, "wrist", n_auxiliary=6, seed=3)
    b = one_shot.inter_joint(y, s, t, "wrist", n_auxiliary=6, seed=3)
    c = one_shot.inter_joint(y, s, t, "wrist", n_auxiliary=6, seed=4)
    assert a.auxiliary_classes == b.auxiliary_classes != c.auxiliary_classes
    assert len(a.auxiliary_classes) == 6 and set(a.auxiliary_classes) <= set(range(21))
    with pytest.raises(ValueError):
        one_shot.inter_joint(y, s, t, "left wrist")


def test_table_5_5_real(utd):
    _, y, s, t = utd
    for train, evaluate in one_shot.INTER_MODAL_ROWS:
        split = one_shot.inter_modal(y, s, t, train, evaluate)
        assert (split.auxiliary_modality, split.evaluation_modality) == (train, evaluate) and split.inter_modal
        assert (len(split.auxiliary), len(split.queries), len(split.references)) == (861, 834, 27)
        assert split.evaluation_classes == tuple(range(27))
    with pytest.raises(ValueError):
        one_shot.inter_modal(y, s, t, "skeleton", "skeleton")


def test_synthetic_full_grid_sizes():
    y, s, t = grid()
    split = one_shot.auxiliary_reduction(y, s, t, 23)
    assert (len(split.auxiliary), len(split.queries), len(split.references)) == (23 * 32, 4 * 32 - 4, 4)
    assert len(one_shot.table_5_3(y, s, t)) == 6


def test_missing_reference_raises():
    y, s, t = grid(missing={(25, 1, 1)})
    with pytest.raises(ValueError, match="a25_s1_t1"):
        one_shot.auxiliary_reduction(y, s, t, 23)
    one_shot.auxiliary_reduction(y, s, t, 25)  # a25 is then auxiliary: no reference needed


def test_random_class_split_seeded():
    y, s, t = grid(missing={(8, 1, 4)})
    a, b = one_shot.random_class_split(y, s, t, 11, seed=0), one_shot.random_class_split(y, s, t, 11, seed=0)
    c = one_shot.random_class_split(y, s, t, 11, seed=1)
    assert a.auxiliary_classes == b.auxiliary_classes and np.array_equal(a.queries, b.queries)
    assert a.auxiliary_classes != c.auxiliary_classes
    for split in (a, c):
        assert len(split.auxiliary_classes) == 11 and len(split.evaluation_classes) == 16
        assert not set(split.auxiliary_classes) & set(split.evaluation_classes)
        assert len(split.auxiliary) + len(split.queries) + len(split.references) == len(y)
        split.check(y)


def test_check_catches_leaks():
    y, s, t = grid()
    good = one_shot.auxiliary_reduction(y, s, t, 23)
    leak = one_shot.OneShotSplit("leak", np.append(good.auxiliary, good.queries[0]), good.queries, good.references,
                                 good.auxiliary_classes + (23,), good.evaluation_classes)
    with pytest.raises(ValueError):
        leak.check(y)
    two_refs = one_shot.OneShotSplit("two", good.auxiliary, good.queries[1:], np.append(good.references, good.queries[0]),
                                     good.auxiliary_classes, good.evaluation_classes)
    with pytest.raises(ValueError):
        two_refs.check(y)


def test_carve_validation_classes():
    y, s, t = grid()
    split = one_shot.auxiliary_reduction(y, s, t, 23)
    fit, val = one_shot.carve_validation_classes(split, y, s, t, 4, seed=0)
    assert len(val.evaluation_classes) == 4 and set(val.evaluation_classes) <= set(split.auxiliary_classes)
    assert not set(val.evaluation_classes) & set(split.evaluation_classes)
    assert set(fit.auxiliary_classes) | set(val.evaluation_classes) == set(split.auxiliary_classes)
    assert np.array_equal(fit.queries, split.queries) and np.array_equal(fit.references, split.references)
    assert list(y[val.references]) == list(val.evaluation_classes)
    assert not np.intersect1d(fit.auxiliary, np.concatenate([val.queries, val.references])).size
    assert len(fit.auxiliary) + len(val.queries) + len(val.references) == len(split.auxiliary)
    fit.check(y)
    val.check(y)


def test_carve_validation_classes_always_holds_out_the_given_classes():
    y, s, t = grid()
    split = one_shot.auxiliary_reduction(y, s, t, 23)
    thigh = [c for c in split.auxiliary_classes if c in one_shot.PLACEMENT_CLASSES["thigh"]]
    assert thigh == [21, 22]  # actions 22 and 23
    for seed in range(5):
        fit, val = one_shot.carve_validation_classes(split, y, s, t, 8, seed=seed, always=thigh)
        assert len(val.evaluation_classes) == 8 and set(thigh) <= set(val.evaluation_classes)
        assert not set(thigh) & set(fit.auxiliary_classes) and not set(thigh) & set(y[fit.auxiliary])
        assert list(y[val.references]) == list(val.evaluation_classes)
        val.check(y)
        # the other six are drawn as a plain draw of six from the remaining classes would draw them
        rest = [c for c in split.auxiliary_classes if c not in thigh]
        drawn = np.random.default_rng(seed).choice(rest, size=6, replace=False)
        assert set(val.evaluation_classes) == set(thigh) | set(int(c) for c in drawn)
    # without `always`, the draw is the one the search has always made
    _, plain = one_shot.carve_validation_classes(split, y, s, t, 8, seed=3)
    expected = np.sort(np.random.default_rng(3).choice(split.auxiliary_classes, size=8, replace=False))
    assert list(plain.evaluation_classes) == [int(c) for c in expected]
    with pytest.raises(ValueError, match="always-held-out classes"):
        one_shot.carve_validation_classes(split, y, s, t, 8, seed=0, always=[25])  # an evaluation class
    with pytest.raises(ValueError, match="always-held-out classes"):
        one_shot.carve_validation_classes(split, y, s, t, 1, seed=0, always=thigh)
