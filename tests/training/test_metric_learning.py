"""Loss/miner wiring, the m-per-class sampler, and one-shot learning on a small synthetic image set."""

import numpy as np
import pytest
import torch
from torch import nn

from thesis_lib.data.one_shot import carve_validation_classes, class_split
from thesis_lib.training.metric_learning import (MetricLearningConfig, MetricLearningDataModule, MetricLearningModule,
                                                 build_embedder, build_loss_and_miner,
                                                 evaluate_split, fit_and_evaluate, m_per_class_sampler,
                                                 representation)

N_CLASSES, PER_CLASS = 16, 24
EVALUATION = (1, 4, 6, 9, 12, 14)


pytestmark = pytest.mark.usefixtures("one_thread")  # tests/conftest.py


def tiny_trunk():
    return nn.Sequential(nn.Conv2d(3, 16, 3, padding=1), nn.BatchNorm2d(16), nn.ReLU(),
                         nn.Conv2d(16, 32, 3, stride=2, padding=1), nn.BatchNorm2d(32), nn.ReLU(),
                         nn.Conv2d(32, 64, 3, stride=2, padding=1), nn.BatchNorm2d(64), nn.ReLU(),
                         nn.AdaptiveAvgPool2d(1), nn.Flatten())


def stripe_images(seed=0, size=32):
    """Class c: stripes at orientation c * 180 / 16 degrees (random phase), drowned in nuisance:
    a random background colour, a random bright rectangle and pixel noise. An untrained network's
    embedding follows the nuisance; a learned one must pick out orientation, which transfers to
    the held-out orientations. (subject, trial) = (1 + i // 4, 1 + i % 4) as in UTD-MHAD."""
    rng = np.random.default_rng(seed)
    yy, xx = np.mgrid[0:size, 0:size].astype(np.float32)
    images, labels, subjects, trials = [], [], [], []
    for c in range(N_CLASSES):
        theta = np.pi * c / N_CLASSES
        for i in range(PER_CLASS):
            wave = np.sin(2 * np.pi / 6 * (np.cos(theta) * xx + np.sin(theta) * yy) + rng.uniform(0, 2 * np.pi))
            img = np.broadcast_to(rng.uniform(60, 200, 3), (size, size, 3)).copy()
            x0, y0 = rng.integers(0, size - 8, 2)
            w, h = rng.integers(6, 16, 2)
            img[y0:y0 + h, x0:x0 + w] = rng.uniform(0, 255, 3)
            img += 50 * wave[..., None] * rng.uniform(0.5, 1.0, 3) + rng.normal(0, 15, img.shape)
            images.append(np.clip(img, 0, 255).astype(np.uint8))
            labels.append(c), subjects.append(1 + i // 4), trials.append(1 + i % 4)
    return np.stack(images), np.array(labels), np.array(subjects), np.array(trials)


@pytest.fixture(scope="module")
def stripes():
    images, y, s, t = stripe_images()
    aux = [c for c in range(N_CLASSES) if c not in EVALUATION]
    return images, y, s, t, class_split(y, s, t, aux, EVALUATION, name="stripes")


def fast_config(**changes):
    return MetricLearningConfig(**{"trunk": tiny_trunk, "embedding_size": 32, "hidden_size": 64, "optimizer": "adamw",
                                   "lr": 3e-3, "schedule": "one_cycle", "max_epochs": 3, "num_workers": 0, **changes})


def test_thesis_defaults():
    c = MetricLearningConfig()
    assert (c.trunk, c.embedding_size, c.optimizer, c.lr, c.max_epochs, c.batch_size, c.m_per_class) == \
        ("resnet18", 128, "rmsprop", 1e-6, 100, 32, 4)
    assert (c.alpha, c.beta, c.miner, c.miner_epsilon, c.triplet_margin) == (0.5, 0.5, "multi_similarity", 0.05, 0.1)
    assert MetricLearningConfig.sl_dml().metric_loss == "triplet_margin"
    assert (MetricLearningConfig.skeleton_dml().alpha, MetricLearningConfig.skeleton_dml().beta) == (1.0, 1.0)
    with pytest.raises(ValueError):
        MetricLearningConfig(batch_size=30)
    with pytest.raises(ValueError):
        MetricLearningConfig(metric_loss="contrastive")


def test_miner_returns_hard_pairs():
    from pytorch_metric_learning import losses, miners

    loss, miner = build_loss_and_miner(MetricLearningConfig())
    assert isinstance(loss, losses.MultiSimilarityLoss) and isinstance(miner, miners.MultiSimilarityMiner)
    assert miner.epsilon == 0.05
    assert build_loss_and_miner(MetricLearningConfig.sl_dml())[0].margin == 0.1
    torch.manual_seed(0)
    y = torch.arange(32) // 4
    emb = torch.randn(32, 16)
    a1, p, a2, n = miner(emb, y)
    assert len(a1) > 0 and len(a2) > 0
    assert (y[a1] == y[p]).all() and (a1 != p).all() and (y[a2] != y[n]).all()


@pytest.mark.parametrize("metric_loss", ["multi_similarity", "triplet_margin"])
def test_loss_decreases(metric_loss):
    torch.manual_seed(0)
    config = fast_config(metric_loss=metric_loss)
    module = MetricLearningModule(build_embedder(config, 4), metric_loss=metric_loss, lr=1e-3)
    x, y = torch.randn(16, 3, 16, 16), torch.arange(16) // 4
    x = x + y[:, None, None, None].float()  # separable classes
    opt = torch.optim.AdamW(module.parameters(), lr=3e-3)
    first = None
    for _ in range(25):
        terms = module.loss_terms(x, y)
        first = terms if first is None else first
        opt.zero_grad()
        terms["loss"].backward()
        opt.step()
    module.eval()
    last = module.loss_terms(x, y)
    assert first["mined"] > 0
    assert last["loss"] < 0.5 * first["loss"]
    assert last["metric_loss"] < first["metric_loss"] and last["ce_loss"] < first["ce_loss"]
    assert torch.isclose(first["loss"], 0.5 * first["metric_loss"] + 0.5 * first["ce_loss"])


def test_m_per_class_sampler():
    labels = np.repeat(np.arange(10), 12)
    batches = np.array(list(m_per_class_sampler(labels, 4, 32))).reshape(-1, 32)
    assert len(batches) == len(labels) // 32
    for b in batches:
        assert sorted(np.bincount(labels[b], minlength=10)[np.unique(labels[b])]) == [4] * 8
    # three classes cannot fill 32 with distinct classes (Table 5.3's 3/24): still samples, m in a row
    few = np.repeat(np.arange(3), 32)
    order = np.array(list(m_per_class_sampler(few, 4, 32)))
    assert len(order) >= 32 and set(few[order]) == {0, 1, 2}


def test_datamodule_reindexes_auxiliary_labels():
    images = np.zeros((20, 8, 8, 3), np.uint8)
    y, s, t = np.repeat([3, 7, 8, 9], 5), np.tile([1, 1, 2, 2, 3], 4), np.tile([1, 2, 1, 2, 1], 4)
    split = class_split(y, s, t, (7, 9, 3), (8,), name="toy")
    dm = MetricLearningDataModule(images, y, split, batch_size=8, num_workers=0)
    assert dm.num_classes == 3
    assert dm.train_labels[split.auxiliary].tolist() == [2] * 5 + [0] * 5 + [1] * 5
    x, lab, idx = next(iter(dm.train_dataloader()))
    assert x.shape == (8, 3, 8, 8) and set(lab.tolist()) <= {0, 1, 2}
    assert np.isin(idx.numpy(), split.auxiliary).all()


def test_one_shot_learning_on_held_out_classes(stripes):
    """Trained 3 epochs (~5 s): far above chance (1/6) on 6 orientations never seen in training,
    while the same network untrained is near chance."""
    images, y, s, t, split = stripes
    config = fast_config()
    torch.manual_seed(config.seed)
    untrained = evaluate_split(build_embedder(config, len(split.auxiliary_classes)), images, y, split)
    run = fit_and_evaluate(images, y, split, config)
    assert run.result.n_classes == 6 and run.result.n_queries == 6 * (PER_CLASS - 1)
    assert untrained.accuracy < 0.35
    assert run.accuracy > 0.7, run.history
    assert run.selection == "final epoch (3)" and run.epochs_trained == 3


def test_selection_on_held_out_auxiliary_classes(stripes, tmp_path):
    images, y, s, t, split = stripes
    fit, val = carve_validation_classes(split, y, s, t, 3, seed=0)
    run = fit_and_evaluate(images, y, fit, fast_config(max_epochs=2, selection="val"), val_split=val,
                           log_dir=tmp_path, run_name="val")
    assert run.selection.startswith("best one-shot accuracy on 3 held-out auxiliary classes")
    assert any("val_one_shot_acc" in h for h in run.history)
    assert (tmp_path / "val" / "result.json").is_file()
    with pytest.raises(ValueError, match="validation split"):
        fit_and_evaluate(images, y, fit, fast_config(selection="val"))
    leaky = class_split(y, s, t, fit.auxiliary_classes[:5], (EVALUATION[0],), name="leaky")
    with pytest.raises(ValueError, match="overlap"):
        fit_and_evaluate(images, y, fit, fast_config(selection="val"), val_split=leaky)


def test_evaluation_on_the_trunk_features_scores_the_trained_trunk_output(stripes):
    images, y, s, t, split = stripes
    config = fast_config(max_epochs=1, evaluate_on="trunk")
    torch.manual_seed(config.seed)
    model = build_embedder(config, len(split.auxiliary_classes))
    run = fit_and_evaluate(images, y, split, config, model=model)
    # the same trained model's trunk output, scored by hand, is what the run reports
    by_hand = evaluate_split(nn.Sequential(model.trunk, nn.Flatten(1)), images, y, split)
    assert run.accuracy == by_hand.accuracy and run.result.n_queries == by_hand.n_queries
    assert run.selection.endswith("one-shot on the trunk features")
    assert fit_and_evaluate(images, y, split, fast_config(max_epochs=1)).selection == "final epoch (1)"
    stage = fit_and_evaluate(images, y, split, fast_config(max_epochs=1, evaluate_on="trunk.5"))  # the 2nd block's ReLU
    assert stage.selection.endswith("one-shot on the trunk.5 features") and 0 < stage.accuracy <= 1
    with pytest.raises(ValueError, match="evaluate_on"):
        fast_config(evaluate_on="head")
    with pytest.raises(ValueError, match="needs an Embedder"):
        representation(nn.Linear(2, 2), "trunk")


def test_mixed_precision_keeps_the_losses_in_fp32(stripes):
    """Under autocast (bf16 on CPU here, fp16 on GPUs) the metric and classifier losses run in fp32."""
    images, y, s, t, split = stripes
    run = fit_and_evaluate(images, y, split, fast_config(max_epochs=1, precision="bf16-mixed"))
    assert run.precision == "bf16-mixed" and np.isfinite(run.history[-1]["train_loss"])
    assert run.accuracy > 1 / 6


def test_benchmark_cli(capsys):
    import argparse
    import json

    from thesis_lib import benchmark

    parser = argparse.ArgumentParser()
    benchmark.configure(parser)
    args = parser.parse_args(["dml", "--size", "32", "--batch-size", "8", "--steps", "1", "--warmup", "0",
                              "--threads", "1"])
    assert benchmark.run(args) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["size"] == 32 and out["batch_size"] == 8 and out["images_per_s"] > 0
    assert (out["trunk"], out["metric_loss"], out["miner"]) == ("resnet18 (random)", "multi_similarity", "multi_similarity")


def test_the_reported_readouts_score_the_same_model_and_leave_the_cell_as_evaluate_on(stripes):
    images, y, s, t, split = stripes
    plain = fit_and_evaluate(images, y, split, fast_config(max_epochs=1, evaluate_on="trunk"))
    config = fast_config(max_epochs=1, evaluate_on="trunk", report_on=["embedding", "trunk", "trunk.5"])
    torch.manual_seed(config.seed)
    model = build_embedder(config, len(split.auxiliary_classes))
    run = fit_and_evaluate(images, y, split, config, model=model)
    # the extra read-outs change neither the training nor the cell
    assert run.accuracy == plain.accuracy and run.history == plain.history
    assert list(run.readouts) == ["trunk", "embedding", "trunk.5"]  # the cell's first, each once
    assert run.readouts["trunk"] == run.accuracy
    assert run.readouts["embedding"] == evaluate_split(model, images, y, split, batch_size=64).accuracy
    assert run.readouts["trunk.5"] == evaluate_split(model.representation("trunk.5"), images, y, split).accuracy
    assert run.summary()["readouts"] == run.readouts and config.report_on == ("embedding", "trunk", "trunk.5")
    default = fit_and_evaluate(images, y, split, fast_config(max_epochs=1))
    assert default.readouts == {"embedding": default.accuracy}  # nothing asked: the cell's read-out alone
    with pytest.raises(ValueError, match="report_on"):
        fast_config(report_on=("head",))
