import numpy as np
import pytest

from thesis_lib.training.classification import (SignalImageClassifier, SignalImageDataModule, SignalImageDataset,
                                                 TrainConfig, fit_and_test, mean_std)
from thesis_lib.data.splits import holdout as carve_validation

from cnn_training_helpers import colour_images, tiny_net

FAST = TrainConfig(max_epochs=4, min_epochs=4, lr=0.05, lr_step_epochs=30, batch_size=8, num_workers=0,
                   accelerator="cpu", devices=1, selection="last", early_stopping_patience=None)


def _dm(images, labels, train, val, test, **kw):
    return SignalImageDataModule(images, labels, train, val, test, batch_size=8, num_workers=kw.pop("num_workers", 0), **kw)


def test_thesis_defaults():
    c = TrainConfig()
    assert (c.lr, c.momentum, c.lr_step_epochs, c.lr_gamma, c.batch_size, c.gradient_clip_val, c.min_epochs) == \
        (0.1, 0.9, 30, 0.1, 40, 0.5, 150)
    assert c.resolved_precision("gpu") == "16-mixed" and c.resolved_precision("cpu") == "32-true"
    s = c.scaled(15)
    assert (s.max_epochs, s.min_epochs, s.lr_step_epochs) == (15, 15, 3)  # one step per fifth, as 30/150


def test_classifier_head_matches_datamodule_classes():
    imgs, y = colour_images(2, num_classes=5)
    dm = _dm(imgs, y, np.arange(10), [], [], class_names=list("abcde"))
    module = SignalImageClassifier(dm.num_classes)
    assert module.net.classifier[-1].out_features == 5


def test_fit_and_test_learns_separable_images(tmp_path):
    imgs, y = colour_images(12)
    idx = np.arange(len(y))
    test = idx[idx % 4 == 0]
    train = idx[idx % 4 != 0]
    res = fit_and_test(_dm(imgs, y, train, [], test), FAST, log_dir=tmp_path, run_name="run",
                       num_classes=3, model=tiny_net(3))
    assert res.metrics["accuracy"] >= 0.9
    assert sorted(res.indices) == sorted(test) and res.confusion.sum() == len(test)
    assert res.selection.startswith("final epoch") and res.epochs_trained == 4
    assert (tmp_path / "run" / "metrics.csv").exists() and (tmp_path / "run" / "result.json").exists()


def test_same_seed_same_numbers(tmp_path):
    imgs, y = colour_images(6)
    idx = np.arange(len(y))
    runs = [fit_and_test(_dm(imgs, y, idx[idx % 3 != 0], [], idx[idx % 3 == 0]), FAST, log_dir=tmp_path,
                         run_name=f"r{i}", num_classes=3, model=tiny_net(3)) for i in range(2)]
    np.testing.assert_array_equal(runs[0].scores, runs[1].scores)


class _Spy:
    """Images that record every access, and which split asked, into a shared event list."""

    def __init__(self, images, test_idx, events):
        self.images, self.test_idx, self.events = images, set(int(i) for i in test_idx), events

    def __len__(self):
        return len(self.images)

    def __getitem__(self, i):
        if int(i) in self.test_idx:
            self.events.append(("test_read", int(i)))
        return self.images[i]


class _FitEnd:
    def __init__(self, events):
        import lightning as L

        class CB(L.Callback):
            def on_fit_end(self_inner, trainer, pl_module):
                events.append(("fit_end", -1))

        self.cb = CB()


@pytest.mark.parametrize("selection,recalibrate", [("val", True), ("last", False)])
def test_test_split_is_read_once_and_only_after_training(tmp_path, selection, recalibrate):
    imgs, y = colour_images(8)
    idx = np.arange(len(y))
    test = idx[idx % 4 == 0]
    rest = idx[idx % 4 != 0]
    fit, val = carve_validation(rest, y, fraction=0.25, seed=0) if selection == "val" else (rest, [])
    events: list = []

    class GuardedDM(SignalImageDataModule):
        calls = 0

        def test_dataloader(self):
            if not any(e[0] == "fit_end" for e in events):
                raise AssertionError("test loader requested before training ended")
            GuardedDM.calls += 1
            return super().test_dataloader()

    dm = GuardedDM(_Spy(imgs, test, events), y, fit, val, test, batch_size=8, num_workers=0)
    cfg = TrainConfig(**{**FAST.__dict__, "selection": selection, "recalibrate_bn": recalibrate,
                         "early_stopping_patience": 1 if selection == "val" else None})
    res = fit_and_test(dm, cfg, log_dir=tmp_path, run_name=selection, num_classes=3, model=tiny_net(3),
                       callbacks=[_FitEnd(events).cb])
    names = [e[0] for e in events]
    end = names.index("fit_end")
    assert "test_read" not in names[:end]  # nothing of the test split during fit/validation
    reads = [e[1] for e in events[end:] if e[0] == "test_read"]
    assert sorted(reads) == sorted(test.tolist())  # every test sample exactly once
    assert GuardedDM.calls == 1
    assert len(res.labels) == len(test)


def test_overlapping_splits_are_refused():
    imgs, y = colour_images(2)
    with pytest.raises(ValueError):
        _dm(imgs, y, [0, 1, 2], [], [2, 3])


def test_selection_val_needs_validation_split(tmp_path):
    imgs, y = colour_images(2)
    with pytest.raises(ValueError):
        fit_and_test(_dm(imgs, y, [0, 1, 2], [], [3]), TrainConfig(**{**FAST.__dict__, "selection": "val"}),
                     log_dir=tmp_path, run_name="x", num_classes=3, model=tiny_net(3))


def test_dataset_resizes_normalises_and_augments_train_only():
    imgs, y = colour_images(2, size=10)
    calls = []

    def aug(img, rng):
        calls.append(1)
        return np.ascontiguousarray(img[:, ::-1])

    dm = _dm(imgs, y, [0, 1, 2], [3], [4, 5], image_size=(12, 20), augment=aug)
    x, label, index = dm.train_dataloader().dataset[0]
    assert tuple(x.shape) == (3, 12, 20) and label == y[0] and index == 0
    dm.test_dataloader().dataset[0]
    dm.val_dataloader().dataset[0]
    assert len(calls) == 1
    raw = SignalImageDataset(imgs, y, [0], normalize=False)[0][0]
    assert float(raw.min()) >= 0 and float(raw.max()) <= 1


def test_carve_validation_by_group_and_stratified():
    labels = np.tile(np.arange(3), 8)
    groups = np.repeat([1, 3, 5, 7], 6)
    train = np.arange(24)
    fit, val = carve_validation(train, labels, fraction=0.25, seed=0, by="group", groups=groups)
    assert len(np.unique(groups[val])) == 1 and not set(groups[val]) & set(groups[fit])
    assert sorted(np.concatenate([fit, val])) == list(train)
    fit, val = carve_validation(train, labels, fraction=0.25, seed=0)
    assert sorted(np.bincount(labels[val]).tolist()) == [2, 2, 2]


def test_mean_std():
    assert mean_std([1.0, 2.0, 3.0]) == (2.0, 1.0)
    assert mean_std([0.5]) == (0.5, 0.0)


def test_recalibrated_batchnorm_statistics_are_those_of_the_training_split(tmp_path):
    import torch

    imgs, y = colour_images(6)
    idx = np.arange(len(y))
    train, test = idx[idx % 3 != 0], idx[idx % 3 == 0]
    net = tiny_net(3)
    cfg = TrainConfig(**{**FAST.__dict__, "recalibrate_bn": True})
    res = fit_and_test(_dm(imgs, y, train, [], test), cfg, log_dir=tmp_path, run_name="bn", num_classes=3, model=net)
    assert "batch-norm statistics recomputed" in res.selection
    x = torch.stack([SignalImageDataset(imgs, y, train)[i][0] for i in range(len(train))])
    with torch.no_grad():
        conv = net[0](x)
    # update_bn uses a cumulative average over batches (of 8, 8, 2 images): compare batch-weighted
    means = [conv[b:b + 8].mean(dim=(0, 2, 3)) for b in range(0, len(x), 8)]
    np.testing.assert_allclose(net[1].running_mean.numpy(), torch.stack(means).mean(0).numpy(), rtol=1e-4, atol=1e-5)
