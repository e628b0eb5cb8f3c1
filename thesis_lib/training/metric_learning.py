"""Training the SL-DML / Skeleton-DML embedder with PyTorch Lightning (thesis Sec. 5.3.4, 5.4.4, 5.5.1).

Loss (Sec. 5.3.4): ``L = alpha * L_metric + beta * L_classifier`` with cross-entropy as the
classifier loss and a metric loss on the embeddings over the pairs a miner selects:

* ``metric_loss="multi_similarity"`` (Skeleton-DML, Sec. 5.4.4): pytorch-metric-learning's
  ``MultiSimilarityLoss`` (its defaults alpha 2, beta 50, base 0.5; the thesis gives no values);
* ``metric_loss="triplet_margin"`` (SL-DML, Sec. 5.3.4): ``TripletMarginLoss`` with margin 0.1;
* the miner is the ``MultiSimilarityMiner`` with epsilon 0.05 for both (Sec. 5.5.1: "For the
  multi similarity miner we used an epsilon of 0.05 while we used a margin of 0.1 for the triplet
  margin loss"); ``miner="triplet_margin"`` (a ``TripletMarginMiner``) and ``miner=None`` exist
  for ablations.

These follow the text. The public code (``skeleton-dml/config``) defaulted to the triplet-margin
loss with margin 0.2 and the multi-similarity miner with epsilon 0.1 (its triplet miner: margin
0.2); the text's 0.1 and 0.05 are used here. The multi-similarity loss is this module's default
because it is the Skeleton-DML choice and the best of Table 5.2 (use :meth:`MetricLearningConfig.sl_dml`
for SL-DML's triplet-margin loss).
``alpha = beta = 0.5`` is the SL-DML default (Sec. 5.5.1); Skeleton-DML does "not apply
weighting" (Sec. 5.4.4), i.e. ``alpha = beta = 1`` (:meth:`MetricLearningConfig.skeleton_dml`).

Optimisation (Sec. 5.5.1): RMSprop, learning rate 1e-6, batch size 32, 100 epochs, a
pre-trained ResNet-18; ``MPerClassSampler`` with m = 4 samples per class in a batch (the public
code; one epoch = as many samples as the training set). The optimiser, learning rate and schedule
are parameters (``adamw`` + ``one_cycle`` for short runs from random initialisation).

Model selection never sees an evaluation class: the final epoch (``selection="last"``), or the
best one-shot accuracy on a validation split carved from the *auxiliary* classes
(:func:`thesis_lib.data.one_shot.carve_validation_classes`, ``selection="val"``). The evaluation
queries and references are embedded once, after training.
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import logging
import tempfile
import time
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence

import lightning as L
import numpy as np
import torch
from torch import nn
from torch.utils.data import DataLoader

from ..data.one_shot import OneShotSplit
from ..metrics.one_shot import OneShotResult, one_shot_evaluate
from ..models.embedder import REPRESENTATION_LAYERS, Embedder, Trunk, describe_trunk, is_representation_layer
from .classification import SignalImageDataset, _EpochRecorder, resolve_accelerator

METRIC_LOSSES = ("multi_similarity", "triplet_margin")
MINERS = ("multi_similarity", "triplet_margin", None)
OPTIMIZERS = ("rmsprop", "adamw", "adam", "sgd")
SCHEDULES = ("none", "one_cycle", "cosine")


@dataclass(frozen=True)
class MetricLearningConfig:
    """One embedder training run; defaults are the thesis values of Sec. 5.5.1 (SL-DML weighting)."""

    trunk: Trunk = "resnet18"
    weights_path: str | None = None  # local state dict of the whole torchvision trunk; None = random init
    embedding_size: int = 128
    hidden_size: int | None = None  # the perceptron's hidden width; None = the trunk's feature size
    metric_loss: str = "multi_similarity"
    miner: str | None = "multi_similarity"
    miner_epsilon: float = 0.05
    triplet_margin: float = 0.1
    triplet_miner_margin: float = 0.2  # only for miner="triplet_margin" (the public code's value)
    alpha: float = 0.5  # weight of the metric loss
    beta: float = 0.5  # weight of the classifier (cross-entropy) loss
    optimizer: str = "rmsprop"
    lr: float = 1e-6
    weight_decay: float = 0.0
    momentum: float = 0.0
    schedule: str = "none"  # "one_cycle": OneCycleLR peaking at ``lr``; "cosine": CosineAnnealingLR per epoch
    max_epochs: int = 100
    batch_size: int = 32
    m_per_class: int = 4
    selection: str = "last"  # "last": final epoch; "val": best one-shot accuracy on held-out auxiliary classes
    image_size: int | None = None  # resize (nearest) to this square size; None = as given
    normalize: bool = True  # ImageNet mean/std (torchvision trunks); False = [0, 1] as the public code
    normalize_embeddings: bool = True  # evaluation distance on L2-normalised embeddings
    # what one-shot evaluation compares: "embedding" (the thesis) or "trunk", the pooled trunk features
    # before the two-layer perceptron (a projection head can discard what the evaluation classes need;
    # Chen et al. 2020, SimCLR, read their representation before it), or "trunk.<submodule>", one stage
    # of the trunk pooled over space (e.g. "trunk.layer3" of a ResNet: models.embedder.StageFeatures)
    evaluate_on: str = "embedding"
    # read-outs scored beside ``evaluate_on`` on the same trained model, for the report only: the cell is
    # ``evaluate_on``'s, chosen beforehand on held-out auxiliary classes, never on these scores
    report_on: tuple[str, ...] = ()
    recalibrate_bn: bool = False  # recompute batch-norm statistics on the training images before evaluation
    gradient_clip_val: float | None = None
    precision: str = "auto"  # "auto": 16-mixed on GPU, 32-true on CPU
    accelerator: str = "auto"
    devices: Any = "auto"
    strategy: str = "auto"
    num_workers: int = 2
    seed: int = 0
    deterministic: bool = False

    def __post_init__(self):
        if self.metric_loss not in METRIC_LOSSES:
            raise ValueError(f"metric_loss must be one of {METRIC_LOSSES}")
        if self.miner not in MINERS:
            raise ValueError(f"miner must be one of {MINERS}")
        if self.optimizer not in OPTIMIZERS:
            raise ValueError(f"optimizer must be one of {OPTIMIZERS}")
        if self.schedule not in SCHEDULES:
            raise ValueError(f"schedule must be one of {SCHEDULES}")
        if self.selection not in ("last", "val"):
            raise ValueError("selection must be 'last' or 'val'")
        if self.batch_size % self.m_per_class:
            raise ValueError("batch_size must be a multiple of m_per_class")
        for name, layer in [("evaluate_on", self.evaluate_on), *(("report_on", r) for r in self.report_on)]:
            if not is_representation_layer(layer):
                raise ValueError(f"{name} must name one of {REPRESENTATION_LAYERS} or 'trunk.<submodule>', "
                                 f"not {layer!r}")
        # params give a list; the frozen config must stay hashable, so store a tuple
        object.__setattr__(self, "report_on", tuple(self.report_on))

    @classmethod
    def sl_dml(cls, **changes) -> "MetricLearningConfig":
        """SL-DML (Sec. 5.3.4): triplet-margin loss with the multi-similarity miner, 0.5 / 0.5."""
        return cls(**{"metric_loss": "triplet_margin", "alpha": 0.5, "beta": 0.5, **changes})

    @classmethod
    def skeleton_dml(cls, **changes) -> "MetricLearningConfig":
        """Skeleton-DML (Sec. 5.4.4): multi-similarity loss and miner, unweighted (1 / 1)."""
        return cls(**{"metric_loss": "multi_similarity", "alpha": 1.0, "beta": 1.0, **changes})

    def resolved_precision(self, accelerator: str) -> str:
        if self.precision != "auto":
            return self.precision
        return "16-mixed" if accelerator in ("gpu", "cuda") else "32-true"

    def describe(self) -> dict:
        d = dataclasses.asdict(self)
        d["trunk"] = describe_trunk(self.trunk, self.weights_path)
        return d


def build_loss_and_miner(config: MetricLearningConfig):
    """The pytorch-metric-learning metric loss and miner of ``config``."""
    from pytorch_metric_learning import losses, miners

    if config.metric_loss == "multi_similarity":
        loss = losses.MultiSimilarityLoss()
    else:
        loss = losses.TripletMarginLoss(margin=config.triplet_margin)
    if config.miner == "multi_similarity":
        miner = miners.MultiSimilarityMiner(epsilon=config.miner_epsilon)
    elif config.miner == "triplet_margin":
        miner = miners.TripletMarginMiner(margin=config.triplet_miner_margin)
    else:
        miner = None
    return loss, miner


# -- data ------------------------------------------------------------------------------------

def m_per_class_sampler(labels, m: int, batch_size: int, length: int | None = None):
    """``MPerClassSampler`` with ``m`` samples per class; one pass = ``length`` (default: len(labels)).

    Where fewer than ``batch_size / m`` classes exist (Table 5.3's 3 auxiliary classes) the
    sampler cannot fill a batch with distinct classes; it then runs without the per-batch
    guarantee (as the public code always did), so classes repeat within a batch.
    """
    from pytorch_metric_learning.samplers import MPerClassSampler

    labels = np.asarray(labels)
    n = len(labels) if length is None else int(length)
    per_batch = batch_size if m * len(np.unique(labels)) >= batch_size else None
    n = max(n, batch_size)
    return MPerClassSampler(labels, m=m, batch_size=per_batch, length_before_new_iter=n)


class MetricLearningDataModule(L.LightningDataModule):
    """Training batches of the auxiliary samples (m per class) and, optionally, a one-shot
    validation split (its queries and references) on held-out auxiliary classes.

    Items are ``(image, label, index)``; training labels are re-indexed to ``0..C-1`` in the
    order of ``split.auxiliary_classes`` (for the cross-entropy); validation labels stay as given.
    """

    def __init__(self, images, labels, split: OneShotSplit, val_split: OneShotSplit | None = None, *,
                 batch_size: int = 32, m_per_class: int = 4, num_workers: int = 2,
                 image_size: int | None = None, normalize: bool = True, augment=None):
        super().__init__()
        self.images, self.labels, self.split, self.val_split = images, np.asarray(labels, dtype=np.int64), split, val_split
        remap = np.full(int(self.labels.max()) + 1, -1, dtype=np.int64)
        remap[list(split.auxiliary_classes)] = np.arange(len(split.auxiliary_classes))
        self.train_labels = remap[self.labels]
        if (self.train_labels[split.auxiliary] < 0).any():
            raise ValueError("an auxiliary sample is not of an auxiliary class")
        if val_split is not None and np.intersect1d(split.auxiliary, np.concatenate([val_split.queries, val_split.references])).size:
            raise ValueError("validation samples are also training samples")
        self.batch_size, self.m, self.num_workers = int(batch_size), int(m_per_class), int(num_workers)
        self.image_size, self.normalize, self.augment = image_size, normalize, augment

    @property
    def num_classes(self) -> int:
        return len(self.split.auxiliary_classes)

    def _loader(self, ds, **kw) -> DataLoader:
        return DataLoader(ds, batch_size=self.batch_size, num_workers=self.num_workers,
                          persistent_workers=self.num_workers > 0, pin_memory=torch.cuda.is_available(), **kw)

    def train_dataloader(self) -> DataLoader:
        idx = self.split.auxiliary
        ds = SignalImageDataset(self.images, self.train_labels, idx, image_size=self.image_size,
                                augment=self.augment, normalize=self.normalize)
        sampler = m_per_class_sampler(self.train_labels[idx], self.m, self.batch_size)
        return self._loader(ds, sampler=sampler, drop_last=True)

    def train_eval_dataloader(self) -> DataLoader:
        """The training images without augmentation, in order (batch-norm recalibration)."""
        return self._loader(SignalImageDataset(self.images, self.train_labels, self.split.auxiliary,
                                               image_size=self.image_size, normalize=self.normalize))

    def val_dataloader(self) -> DataLoader:
        if self.val_split is None:
            return []
        idx = np.concatenate([self.val_split.references, self.val_split.queries])
        return self._loader(SignalImageDataset(self.images, self.labels, idx, image_size=self.image_size,
                                               normalize=self.normalize))


# -- model -----------------------------------------------------------------------------------

class MetricLearningModule(L.LightningModule):
    """``alpha * metric loss + beta * cross-entropy`` on an :class:`Embedder`.

    With a validation split, every validation epoch logs ``val_one_shot_acc`` (1-NN of the
    held-out auxiliary queries among their references) for model selection.
    """

    def __init__(self, model: Embedder, *, metric_loss: str = "multi_similarity", miner: str | None = "multi_similarity",
                 miner_epsilon: float = 0.05, triplet_margin: float = 0.1, triplet_miner_margin: float = 0.2,
                 alpha: float = 0.5, beta: float = 0.5, optimizer: str = "rmsprop", lr: float = 1e-6,
                 weight_decay: float = 0.0, momentum: float = 0.0, schedule: str = "none",
                 val_references: Sequence[int] = (), normalize_embeddings: bool = True,
                 evaluate_on: str = "embedding"):
        super().__init__()
        self.save_hyperparameters(ignore=["model", "val_references"])
        self.model = model
        cfg = MetricLearningConfig(metric_loss=metric_loss, miner=miner, miner_epsilon=miner_epsilon,
                                   triplet_margin=triplet_margin, triplet_miner_margin=triplet_miner_margin)
        self.metric_loss, self.miner = build_loss_and_miner(cfg)
        self.ce = nn.CrossEntropyLoss()
        if beta and model.classifier is None:
            raise ValueError("beta > 0 needs an embedder with a classifier head")
        self.val_references = set(int(i) for i in val_references)
        self._val_parts: list[tuple[torch.Tensor, torch.Tensor, torch.Tensor]] = []

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.model(x)

    def loss_terms(self, x: torch.Tensor, y: torch.Tensor) -> dict[str, torch.Tensor]:
        """Total loss and its parts for one batch; ``mined`` is the number of mined pairs."""
        hp = self.hparams
        emb = self.model(x)
        # the metric losses exponentiate similarities (MS: exp(50 s)); keep them in fp32
        with torch.autocast(device_type=emb.device.type, enabled=False):
            emb32 = emb.float()
            pairs = self.miner(emb32, y) if self.miner is not None else None
            metric = self.metric_loss(emb32, y, pairs) if hp.alpha else emb32.new_zeros(())
            ce = self.ce(self.model.classify(emb32), y) if hp.beta else emb32.new_zeros(())
        # pairs: (anchor, positive, anchor, negative) from the MS miner, (anchor, positive, negative) triplets
        mined = 0 if pairs is None else len(pairs[0]) + (len(pairs[2]) if len(pairs) == 4 else 0)
        return {"loss": hp.alpha * metric + hp.beta * ce, "metric_loss": metric, "ce_loss": ce,
                "mined": emb32.new_tensor(float(mined))}

    def training_step(self, batch, batch_idx):
        x, y, _ = batch
        terms = self.loss_terms(x, y)
        for k, v in terms.items():
            self.log(f"train_{k}", v, on_step=False, on_epoch=True, sync_dist=True, batch_size=len(y))
        return terms["loss"]

    def on_validation_epoch_start(self):
        self._val_parts = []

    def validation_step(self, batch, batch_idx):
        x, y, idx = batch
        self._val_parts.append((idx, y, representation(self.model, self.hparams.evaluate_on)(x).float()))

    def on_validation_epoch_end(self):
        if not self._val_parts:
            return
        idx, y, emb = (torch.cat([p[i] for p in self._val_parts]) for i in range(3))
        if self.trainer.world_size > 1:
            idx, y, emb = (self.all_gather(t).flatten(0, 1) for t in (idx, y, emb))
        idx, y, emb = idx.cpu().numpy(), y.cpu().numpy(), emb.cpu()
        _, first = np.unique(idx, return_index=True)
        idx, y, emb = idx[first], y[first], emb[first]
        is_ref = np.isin(idx, list(self.val_references))
        res = one_shot_evaluate(emb[~is_ref], y[~is_ref], emb[is_ref], y[is_ref],
                                normalize=self.hparams.normalize_embeddings)
        self.log("val_one_shot_acc", res.accuracy, on_epoch=True, sync_dist=False)
        self._val_parts = []

    def configure_optimizers(self):
        hp = self.hparams
        params = self.parameters()
        if hp.optimizer == "rmsprop":
            opt = torch.optim.RMSprop(params, lr=hp.lr, momentum=hp.momentum, weight_decay=hp.weight_decay)
        elif hp.optimizer == "adamw":
            opt = torch.optim.AdamW(params, lr=hp.lr, weight_decay=hp.weight_decay)
        elif hp.optimizer == "adam":
            opt = torch.optim.Adam(params, lr=hp.lr, weight_decay=hp.weight_decay)
        else:
            opt = torch.optim.SGD(params, lr=hp.lr, momentum=hp.momentum, weight_decay=hp.weight_decay)
        if hp.schedule == "none":
            return opt
        if hp.schedule == "one_cycle":
            sched = torch.optim.lr_scheduler.OneCycleLR(opt, max_lr=hp.lr,
                                                        total_steps=int(self.trainer.estimated_stepping_batches))
            return {"optimizer": opt, "lr_scheduler": {"scheduler": sched, "interval": "step"}}
        sched = torch.optim.lr_scheduler.CosineAnnealingLR(opt, T_max=max(1, int(self.trainer.max_epochs)))
        return {"optimizer": opt, "lr_scheduler": {"scheduler": sched, "interval": "epoch"}}


# -- embedding and evaluation ----------------------------------------------------------------

def representation(model: nn.Module, layer: str = "embedding") -> nn.Module:
    """The module whose output one-shot evaluation compares (``MetricLearningConfig.evaluate_on``):
    ``model`` itself for ``"embedding"``, else ``model.representation(layer)`` (an :class:`Embedder`'s)."""
    if layer == "embedding":
        return model
    if not hasattr(model, "representation"):
        raise ValueError(f"evaluate_on={layer!r} needs an Embedder (or a model with representation()), "
                         f"not {type(model).__name__}")
    return model.representation(layer)


@torch.no_grad()
def embed(model: nn.Module, images, indices, *, batch_size: int = 64, image_size: int | None = None,
          normalize: bool = True, num_workers: int = 0, device: str | torch.device | None = None) -> np.ndarray:
    """Embeddings (``len(indices) x d``, float32) of ``images[indices]`` in eval mode, in order."""
    device = torch.device(device) if device is not None else next(model.parameters()).device
    was_training = model.training
    model.eval()
    ds = SignalImageDataset(images, np.zeros(int(max(indices, default=0)) + 1, dtype=np.int64), indices,
                            image_size=image_size, normalize=normalize)
    out = [model(x.to(device)).float().cpu() for x, _, _ in DataLoader(ds, batch_size=batch_size, num_workers=num_workers)]
    model.train(was_training)
    return torch.cat(out).numpy() if out else np.zeros((0, 0), np.float32)


def evaluate_split(model: nn.Module, images, labels, split: OneShotSplit, *, batch_size: int = 64,
                   image_size: int | None = None, normalize: bool = True, normalize_embeddings: bool = True,
                   num_workers: int = 0) -> OneShotResult:
    """One-shot accuracy of ``model`` on ``split``'s queries against its references."""
    labels = np.asarray(labels)
    kw = dict(batch_size=batch_size, image_size=image_size, normalize=normalize, num_workers=num_workers)
    refs = embed(model, images, split.references, **kw)
    queries = embed(model, images, split.queries, **kw)
    return one_shot_evaluate(queries, labels[split.queries], refs, labels[split.references],
                             normalize=normalize_embeddings)


@dataclass
class OneShotRunResult:
    """One training run and its single evaluation on the split's evaluation classes."""

    accuracy: float
    result: OneShotResult
    split: str
    selection: str
    selected_epoch: int
    epochs_trained: int
    trunk: str
    fit_seconds: float
    precision: str
    log_dir: str | None
    history: list[dict] = field(default_factory=list)
    # one-shot accuracy by read-out (``MetricLearningConfig.report_on``), ``accuracy``'s first
    readouts: dict[str, float] = field(default_factory=dict)

    def summary(self) -> dict:
        return {"accuracy": self.accuracy, "split": self.split, "selection": self.selection,
                "selected_epoch": self.selected_epoch, "epochs_trained": self.epochs_trained, "trunk": self.trunk,
                "fit_seconds": self.fit_seconds, "precision": self.precision, "n_queries": self.result.n_queries,
                "n_classes": self.result.n_classes, "readouts": self.readouts}


@contextlib.contextmanager
def _quiet_lightning():
    """Silence Lightning's start-up banners (GPU available, TPU, ...) for this run only."""
    loggers = [logging.getLogger(n) for n in ("lightning.pytorch", "lightning.fabric", "lightning")]
    levels = [lg.level for lg in loggers]
    for lg in loggers:
        lg.setLevel(logging.WARNING)
    try:
        with warnings.catch_warnings():
            # Lightning 2.6 on torch 2.14 warns about its own use of a deprecated pytree class
            warnings.filterwarnings("ignore", message=r".*LeafSpec.*")
            warnings.filterwarnings("ignore", message=r".*does not have many workers.*")
            yield
    finally:
        for lg, lv in zip(loggers, levels):
            lg.setLevel(lv)


def build_embedder(config: MetricLearningConfig, num_classes: int) -> Embedder:
    return Embedder(num_classes if config.beta else None, trunk=config.trunk, embedding_size=config.embedding_size,
                    hidden_size=config.hidden_size, weights_path=config.weights_path)


def fit_and_evaluate(images, labels, split: OneShotSplit, config: MetricLearningConfig, *, eval_images=None,
                     val_split: OneShotSplit | None = None, log_dir: str | Path | None = None,
                     run_name: str = "dml", model: Embedder | None = None, augment=None,
                     callbacks: Sequence[L.Callback] = ()) -> OneShotRunResult:
    """Train the embedder on ``split.auxiliary``, select a model, then evaluate the split once.

    ``images[i]``: the H x W x 3 uint8 image of sample ``i`` in the training modality;
    ``eval_images`` (default ``images``): the images in the evaluation modality (inter-modal
    protocols); ``labels``: zero-based classes of the same samples. ``val_split`` (with
    ``config.selection == "val"``): a one-shot split over held-out auxiliary classes
    (:func:`~thesis_lib.data.one_shot.carve_validation_classes`); the checkpoint of best
    ``val_one_shot_acc`` is evaluated. ``model`` replaces the configured :class:`Embedder`.
    """
    from lightning.pytorch.callbacks import ModelCheckpoint
    from lightning.pytorch.loggers import CSVLogger

    use_val = config.selection == "val"
    if use_val and val_split is None:
        raise ValueError("selection='val' needs a validation split of held-out auxiliary classes")
    if val_split is not None and set(val_split.evaluation_classes) & set(split.evaluation_classes) and not split.inter_modal:
        raise ValueError("the validation classes overlap the evaluation classes")
    labels = np.asarray(labels, dtype=np.int64)
    L.seed_everything(config.seed, workers=True, verbose=False)
    trunk = "custom model" if model is not None else describe_trunk(config.trunk, config.weights_path)
    model = model if model is not None else build_embedder(config, len(split.auxiliary_classes))
    module = MetricLearningModule(
        model, metric_loss=config.metric_loss, miner=config.miner, miner_epsilon=config.miner_epsilon,
        triplet_margin=config.triplet_margin, triplet_miner_margin=config.triplet_miner_margin, alpha=config.alpha,
        beta=config.beta, optimizer=config.optimizer, lr=config.lr, weight_decay=config.weight_decay,
        momentum=config.momentum, schedule=config.schedule,
        val_references=val_split.references if use_val else (), normalize_embeddings=config.normalize_embeddings,
        evaluate_on=config.evaluate_on)
    dm = MetricLearningDataModule(images, labels, split, val_split if use_val else None, batch_size=config.batch_size,
                                  m_per_class=config.m_per_class, num_workers=config.num_workers,
                                  image_size=config.image_size, normalize=config.normalize, augment=augment)
    tmp = tempfile.TemporaryDirectory(prefix="dml_") if log_dir is None else None
    base = Path(tmp.name if tmp else log_dir)
    recorder = _EpochRecorder()
    cbs: list[L.Callback] = [recorder, *callbacks]
    ckpt = None
    if use_val:
        ckpt = ModelCheckpoint(dirpath=str(base / run_name / "checkpoints"), monitor="val_one_shot_acc", mode="max",
                               save_top_k=1, filename="best-{epoch}", save_weights_only=True)
        cbs.append(ckpt)
    accelerator = resolve_accelerator(config.accelerator)
    precision = config.resolved_precision(accelerator)
    logger = CSVLogger(save_dir=str(base), name=run_name, version="") if log_dir is not None else False
    try:
        with _quiet_lightning():
            trainer = L.Trainer(accelerator=accelerator, devices=config.devices, strategy=config.strategy,
                                precision=precision, max_epochs=config.max_epochs, logger=logger, callbacks=cbs,
                                gradient_clip_val=config.gradient_clip_val, limit_val_batches=1.0 if use_val else 0,
                                num_sanity_val_steps=0, deterministic=config.deterministic, enable_progress_bar=False,
                                enable_model_summary=False, enable_checkpointing=use_val, log_every_n_steps=1,
                                default_root_dir=str(base))
            t0 = time.perf_counter()
            trainer.fit(module, datamodule=dm)
            fit_seconds = time.perf_counter() - t0
        epochs = trainer.current_epoch
        if use_val and ckpt.best_model_path:
            best = ckpt.best_model_path
            selected = int(Path(best).stem.split("epoch=")[-1]) + 1
            module.load_state_dict(torch.load(best, map_location=module.device, weights_only=True)["state_dict"])
            selection = f"best one-shot accuracy on {len(val_split.evaluation_classes)} held-out auxiliary classes " \
                        f"(epoch {selected} of {epochs})"
        else:
            selected, selection = epochs, f"final epoch ({epochs})"
    finally:
        if tmp is not None:
            tmp.cleanup()
    if config.recalibrate_bn:
        from torch.optim.swa_utils import update_bn

        update_bn(dm.train_eval_dataloader(), module.model, device=module.device)
        selection += ", batch-norm statistics recomputed on the training images"
    if config.evaluate_on != "embedding":
        selection += f", one-shot on the {config.evaluate_on} features"
    # the cell's evaluation: the selected model, read at ``evaluate_on``, once
    evaluated = images if eval_images is None else eval_images
    eval_kw = dict(batch_size=max(config.batch_size, 64), image_size=config.image_size, normalize=config.normalize,
                   normalize_embeddings=config.normalize_embeddings)
    result = evaluate_split(representation(module.model, config.evaluate_on), evaluated, labels, split, **eval_kw)
    # the other read-outs of the same model, reported beside the cell and never used to choose anything
    readouts = {config.evaluate_on: result.accuracy}
    for layer in dict.fromkeys(config.report_on):
        if layer not in readouts:
            readouts[layer] = evaluate_split(representation(module.model, layer), evaluated, labels, split,
                                             **eval_kw).accuracy
    run = OneShotRunResult(accuracy=result.accuracy, result=result, split=split.name, selection=selection,
                           selected_epoch=selected, epochs_trained=epochs,
                           trunk=trunk,
                           fit_seconds=fit_seconds, precision=precision,
                           log_dir=None if log_dir is None else str(base / run_name), history=recorder.history,
                           readouts=readouts)
    if log_dir is not None and trainer.is_global_zero:
        path = base / run_name / "result.json"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps({**run.summary(), "config": config.describe()}, indent=1, default=str))
    return run


# -- benchmark -------------------------------------------------------------------------------

def benchmark_training(*, size: int = 64, batch_size: int = 32, steps: int = 5, warmup: int = 2, n_classes: int = 8,
                       trunk: Trunk = "resnet18", metric_loss: str = "multi_similarity", threads: int | None = None,
                       device: str = "cpu", seed: int = 0) -> dict:
    """Embedding-training throughput (images/s) of the configured loss on random in-memory images.

    The training step is the module's (:meth:`MetricLearningModule.loss_terms` + RMSprop step):
    ResNet-18 trunk, embedder, classifier, miner and metric loss, ``size`` px, ``batch_size``
    images with m = 4 per class; ``warmup`` untimed steps, then ``steps`` timed ones.
    """
    if threads is not None:
        torch.set_num_threads(threads)
    torch.manual_seed(seed)
    config = MetricLearningConfig(trunk=trunk, metric_loss=metric_loss)
    module = MetricLearningModule(build_embedder(config, n_classes), metric_loss=metric_loss, lr=1e-6).to(device)
    opt = torch.optim.RMSprop(module.parameters(), lr=1e-6)
    x = torch.randn(batch_size, 3, size, size, device=device)
    y = torch.arange(batch_size, device=device) // config.m_per_class % n_classes
    module.train()
    t0 = None
    for i in range(warmup + steps):
        if i == warmup:
            if device != "cpu":
                torch.cuda.synchronize()
            t0 = time.perf_counter()
        terms = module.loss_terms(x, y)
        opt.zero_grad(set_to_none=True)
        terms["loss"].backward()
        opt.step()
    if device != "cpu":
        torch.cuda.synchronize()
    elapsed = time.perf_counter() - t0
    return {"images_per_s": steps * batch_size / elapsed, "step_s": elapsed / steps, "size": size,
            "batch_size": batch_size, "steps": steps, "warmup": warmup, "trunk": describe_trunk(trunk),
            "metric_loss": metric_loss, "miner": config.miner, "device": device,
            "threads": torch.get_num_threads(), "data": "random tensors (in memory)"}


def configure_benchmark(parser) -> None:
    parser.add_argument("--size", type=int, default=64, help="image side in px")
    parser.add_argument("--batch-size", type=int, default=32)
    parser.add_argument("--steps", type=int, default=5, help="timed training steps")
    parser.add_argument("--warmup", type=int, default=2, help="untimed steps first")
    parser.add_argument("--metric-loss", default="multi_similarity", choices=METRIC_LOSSES)
    parser.add_argument("--trunk", default="resnet18", help="a torchvision model name")
    parser.add_argument("--threads", type=int, default=None)
    parser.add_argument("--device", default="cpu")
    parser.add_argument("--seed", type=int, default=0)


def run_benchmark(args) -> int:
    import sys

    result = benchmark_training(size=args.size, batch_size=args.batch_size, steps=args.steps, warmup=args.warmup,
                                trunk=args.trunk, metric_loss=args.metric_loss, threads=args.threads,
                                device=args.device, seed=args.seed)
    json.dump(result, sys.stdout, indent=1, default=float)
    sys.stdout.write("\n")
    return 0


__all__ = ["MetricLearningConfig", "MetricLearningDataModule", "MetricLearningModule", "OneShotRunResult",
           "build_loss_and_miner", "build_embedder", "m_per_class_sampler", "embed", "evaluate_split",
           "fit_and_evaluate", "benchmark_training", "configure_benchmark", "run_benchmark"]
