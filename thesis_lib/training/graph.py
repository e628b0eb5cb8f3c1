"""Training and evaluating the Fusion-GCN AGCN with PyTorch Lightning (thesis §4.4.2).

Thesis §4.4.2 for UTD-MHAD: "a cosine annealing learning rate scheduler with a total of 60
epochs, warm restarts after 20 and 40 epochs, an initial learning rate of 1e-3 and ADAM
optimization"; the public code adds weight decay 0.01 and batch size 8. ``GraphTrainConfig()``
holds these values. Results are "for the final epoch of the trained model" (§4.4), so the
default selection is ``"last"``; ``"val"`` selects the best epoch on a validation split carved
from the training subjects (never the test split).

Precision: ``"32-true"`` (default, as in the thesis) or ``"bf16-mixed"`` (bf16 autocast, also on
CPU, where it is faster for this network: ``python -m thesis_lib benchmark gcn``).

Pieces: :class:`GraphDataset` / :class:`GraphDataModule` over an ``N x C x T x V x M`` array
(:func:`thesis_lib.representations.graph_input.stack_graph_inputs`), :class:`GraphClassifier`
(the LightningModule around any model, e.g. :func:`thesis_lib.models.fusion.fusion_gcn`),
:func:`fit_and_test` (train, select, test once), :func:`benchmark_throughput` (sequences/s).
"""

from __future__ import annotations

import dataclasses
import json
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Sequence

import lightning as L
import numpy as np
import torch
from torch import nn
from torch.utils.data import DataLoader, Dataset

from ..metrics.classification import classification_metrics, confusion_matrix
from ..outputs import portable_path
from .classification import RunResult, SignalImageClassifier, _EpochRecorder, quiet_lightning, resolve_accelerator

PRECISIONS = ("32-true", "bf16-mixed")


@dataclass(frozen=True)
class GraphTrainConfig:
    """Hyperparameters of one run; the defaults are the thesis / public-code UTD-MHAD protocol."""

    max_epochs: int = 60
    batch_size: int = 8
    lr: float = 1e-3
    weight_decay: float = 0.01
    restart_epochs: int = 20  # CosineAnnealingWarmRestarts T_0 (restarts after 20 and 40 of 60)
    precision: str = "32-true"  # or "bf16-mixed"
    selection: str = "last"  # "last": final epoch (thesis); "val": best validation accuracy
    gradient_clip_val: float | None = None
    accelerator: str = "auto"
    devices: Any = "auto"
    strategy: str = "auto"
    num_workers: int = 0  # the input is an in-memory array
    seed: int = 0
    deterministic: bool = False

    def __post_init__(self):
        if self.selection not in ("val", "last"):
            raise ValueError("selection must be 'val' or 'last'")
        if self.precision not in PRECISIONS:
            raise ValueError(f"precision must be one of {PRECISIONS}")
        if self.max_epochs < 1 or self.restart_epochs < 1:
            raise ValueError("max_epochs and restart_epochs must be >= 1")

    def scaled(self, epochs: int, **changes) -> "GraphTrainConfig":
        """The schedule compressed to ``epochs``: restarts keep their share (a third) of the run."""
        t0 = max(1, round(self.restart_epochs * epochs / self.max_epochs))
        return dataclasses.replace(self, **{"max_epochs": epochs, "restart_epochs": t0, **changes})


class GraphDataset(Dataset):
    """Items ``(x float32 C x T x V x M, label, dataset index)`` of the selected indices."""

    def __init__(self, inputs: np.ndarray, labels, indices):
        self.inputs = inputs
        self.labels = np.asarray(labels, dtype=np.int64)
        self.indices = np.asarray(indices, dtype=np.int64)

    def __len__(self) -> int:
        return len(self.indices)

    def __getitem__(self, i: int):
        idx = int(self.indices[i])
        x = torch.from_numpy(np.ascontiguousarray(self.inputs[idx], dtype=np.float32))
        return x, int(self.labels[idx]), idx


class GraphDataModule(L.LightningDataModule):
    """Train / validation / test loaders over one ``N x C x T x V x M`` input array.

    ``val_idx`` may be empty (final-epoch selection). Index sets must be disjoint.
    """

    def __init__(self, inputs: np.ndarray, labels, train_idx, val_idx, test_idx, *, batch_size: int = 8,
                 num_workers: int = 0, class_names: Sequence[str] | None = None):
        super().__init__()
        if np.asarray(inputs).ndim != 5:
            raise ValueError(f"inputs must be N x C x T x V x M, got shape {np.asarray(inputs).shape}")
        self.inputs, self.labels = inputs, np.asarray(labels, dtype=np.int64)
        self.train_idx, self.val_idx, self.test_idx = (np.asarray(a, dtype=np.int64) for a in (train_idx, val_idx, test_idx))
        sets = [set(a.tolist()) for a in (self.train_idx, self.val_idx, self.test_idx)]
        if (sets[0] & sets[1]) or (sets[0] & sets[2]) or (sets[1] & sets[2]):
            raise ValueError("train/val/test indices overlap")
        self.batch_size, self.num_workers = int(batch_size), int(num_workers)
        self.class_names = list(class_names) if class_names is not None else None

    @property
    def num_classes(self) -> int:
        return len(self.class_names) if self.class_names else int(self.labels.max()) + 1

    def _loader(self, idx, shuffle: bool, drop_last: bool = False) -> DataLoader:
        return DataLoader(GraphDataset(self.inputs, self.labels, idx), batch_size=self.batch_size, shuffle=shuffle,
                          num_workers=self.num_workers, persistent_workers=self.num_workers > 0,
                          pin_memory=torch.cuda.is_available(), drop_last=drop_last)

    def train_dataloader(self) -> DataLoader:
        # a last batch of one sample would break batch norm; only then is it dropped
        return self._loader(self.train_idx, True, drop_last=len(self.train_idx) % self.batch_size == 1)

    def val_dataloader(self) -> DataLoader:
        return self._loader(self.val_idx, False)

    def test_dataloader(self) -> DataLoader:
        return self._loader(self.test_idx, False)


class _Float32CrossEntropy(nn.CrossEntropyLoss):
    def forward(self, logits: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
        return super().forward(logits.float(), target)


class GraphClassifier(SignalImageClassifier):
    """Any ``N x C x T x V x M -> logits`` model, Adam + cosine annealing with warm restarts.

    The steps, the validation metric and the gathering of test predictions (``self.test_outputs``:
    ``indices``, ``labels``, ``scores``, deduplicated across DDP ranks) are the Chapter-3
    classifier's; only the model and the optimiser of the Fusion-GCN code differ.
    """

    def __init__(self, model: nn.Module, num_classes: int, *, lr: float = 1e-3, weight_decay: float = 0.01,
                 restart_epochs: int = 20):
        super().__init__(num_classes, model=model, optimizer="adam", lr=lr, weight_decay=weight_decay)
        self.restart_epochs = int(restart_epochs)
        self.loss = _Float32CrossEntropy()  # under bf16 autocast the loss is taken on fp32 logits

    def configure_optimizers(self):
        hp = self.hparams
        opt = torch.optim.Adam(self.parameters(), lr=hp.lr, weight_decay=hp.weight_decay)
        sched = torch.optim.lr_scheduler.CosineAnnealingWarmRestarts(opt, T_0=self.restart_epochs)
        return {"optimizer": opt, "lr_scheduler": {"scheduler": sched, "interval": "epoch"}}


def fit_and_test(datamodule: GraphDataModule, model: nn.Module | Callable[[], nn.Module], config: GraphTrainConfig, *,
                 log_dir: str | Path | None = None, run_name: str = "gcn", num_classes: int | None = None,
                 callbacks: Sequence[L.Callback] = ()) -> RunResult:
    """Train on the training split, select (final epoch or best validation accuracy), test once.

    ``log_dir=None``: no logger and nothing written (checkpoints for ``selection="val"`` go to a
    temporary folder); otherwise CSV logs, the best checkpoint and ``result.json`` under
    ``log_dir/run_name/``. Quiet: no progress bar, no model summary, no Lightning info lines.
    ``model`` may be a module or a zero-argument factory; a factory is called after seeding with
    ``config.seed``, so the initial weights follow the seed too (e.g.
    ``lambda: fusion_gcn(27, "Skeleton + IMU (Center)")``).
    """
    import tempfile

    from lightning.pytorch.callbacks import ModelCheckpoint
    from lightning.pytorch.loggers import CSVLogger

    num_classes = int(num_classes or datamodule.num_classes)
    use_val = config.selection == "val"
    if use_val and len(datamodule.val_idx) == 0:
        raise ValueError("selection='val' needs a validation split carved from the training data")
    L.seed_everything(config.seed, workers=True, verbose=False)
    if not isinstance(model, nn.Module):
        model = model()
    module = GraphClassifier(model, num_classes, lr=config.lr, weight_decay=config.weight_decay,
                             restart_epochs=config.restart_epochs)
    tmp = None
    if log_dir is None:
        logger, run_dir = False, None
        if use_val:
            tmp = tempfile.TemporaryDirectory(prefix="gcn_ckpt_")
        ckpt_dir = Path(tmp.name) if tmp else None
    else:
        run_dir = Path(log_dir) / run_name
        logger = CSVLogger(save_dir=str(log_dir), name=run_name, version="")
        ckpt_dir = run_dir / "checkpoints"
    recorder = _EpochRecorder()
    cbs: list[L.Callback] = [recorder, *callbacks]
    ckpt = None
    if use_val:
        ckpt = ModelCheckpoint(dirpath=str(ckpt_dir), monitor="val_acc", mode="max", save_top_k=1,
                               filename="best-{epoch}", save_weights_only=True)
        cbs.append(ckpt)
    accelerator = resolve_accelerator(config.accelerator)
    quiet_lightning()  # Lightning's banners and known-harmless warnings out of the executed notebooks
    trainer = L.Trainer(accelerator=accelerator, devices=config.devices, strategy=config.strategy,
                        precision=config.precision, max_epochs=config.max_epochs,
                        gradient_clip_val=config.gradient_clip_val, logger=logger, callbacks=cbs,
                        limit_val_batches=1.0 if use_val else 0, num_sanity_val_steps=0,
                        deterministic=config.deterministic, enable_progress_bar=False,
                        enable_model_summary=False, enable_checkpointing=use_val, log_every_n_steps=1)
    try:
        t0 = time.perf_counter()
        trainer.fit(module, datamodule=datamodule)
        fit_seconds = time.perf_counter() - t0
        epochs = trainer.current_epoch
        if use_val and ckpt.best_model_path:
            best = ckpt.best_model_path
            selected = int(Path(best).stem.split("epoch=")[-1])
            module.load_state_dict(torch.load(best, map_location=module.device, weights_only=True)["state_dict"])
            selection = f"best validation accuracy (epoch {selected + 1} of {epochs})"
        else:
            selected = epochs - 1
            selection = f"final epoch ({epochs})"
        trainer.test(module, datamodule=datamodule, verbose=False)  # the one evaluation of the test split
    finally:
        if tmp is not None:
            tmp.cleanup()
    out = module.test_outputs
    metrics = classification_metrics(out["labels"], out["scores"], num_classes, top_k=5)
    result = RunResult(metrics=metrics, confusion=confusion_matrix(out["labels"], out["scores"], num_classes),
                       labels=out["labels"], scores=out["scores"], indices=out["indices"], selection=selection,
                       selected_epoch=selected + 1, epochs_trained=epochs, init="random (2s-AGCN init)",
                       log_dir=str(run_dir) if run_dir else "", fit_seconds=fit_seconds, precision=config.precision,
                       history=recorder.history)
    if run_dir is not None and trainer.is_global_zero:
        run_dir.mkdir(parents=True, exist_ok=True)
        (run_dir / "result.json").write_text(json.dumps({**result.summary(), "log_dir": portable_path(result.log_dir),
                                                         "config": dataclasses.asdict(config)},
                                                        indent=1, default=str))
    return result


def benchmark_throughput(*, precisions: Sequence[str] = PRECISIONS, batch_size: int = 8, frames: int = 128,
                         variant: str = "Skeleton + IMU (Center)", num_classes: int = 27, steps: int = 6,
                         warmup: int = 2, seed: int = 0, threads: int | None = None) -> dict:
    """Training throughput (sequences/s) of the full AGCN on UTD-MHAD-sized random input.

    Default input: 1 person, ``frames`` = 128, V = 22 (skeleton + two IMU nodes), batch 8; Adam
    steps as in training, the same seed for every precision. After ``warmup`` untimed steps each,
    the precisions take turns step by step and each rate is the batch size over its median step
    time, so a machine shared with other work slows all precisions alike.
    """
    from ..models.fusion import VARIANTS, fusion_gcn

    if threads is not None:
        torch.set_num_threads(threads)
    for precision in precisions:
        if precision not in PRECISIONS:
            raise ValueError(f"precision must be among {PRECISIONS}")
    v = VARIANTS[variant]
    c, nodes = v.in_channels(), v.num_nodes()
    g = torch.Generator().manual_seed(seed)
    x = torch.randn(batch_size, c, frames, nodes, 1, generator=g)
    y = torch.randint(0, num_classes, (batch_size,), generator=g)
    runs = {}
    for precision in precisions:
        torch.manual_seed(seed)
        model = fusion_gcn(num_classes, v).train()
        runs[precision] = (model, torch.optim.Adam(model.parameters(), lr=1e-3, weight_decay=0.01))

    def step(precision: str) -> float:
        model, opt = runs[precision]
        t0 = time.perf_counter()
        with torch.autocast("cpu", dtype=torch.bfloat16, enabled=precision == "bf16-mixed"):
            loss = nn.functional.cross_entropy(model(x).float(), y)
        opt.zero_grad(set_to_none=True)
        loss.backward()
        opt.step()
        return time.perf_counter() - t0

    for precision in precisions:
        for _ in range(warmup):
            step(precision)
    times: dict[str, list[float]] = {p: [] for p in precisions}
    for _ in range(steps):
        for precision in precisions:
            times[precision].append(step(precision))
    model = next(iter(runs.values()))[0]
    return {"input": {"shape_NxCxTxVxM": [batch_size, c, frames, nodes, 1], "variant": variant,
                      "data": "synthetic normal", "steps": steps, "warmup": warmup,
                      "torch_threads": torch.get_num_threads()},
            "parameters": sum(p.numel() for p in model.parameters()),
            "sequences_per_s": {p: batch_size / float(np.median(t)) for p, t in times.items()},
            "step_seconds": {p: [round(s, 4) for s in t] for p, t in times.items()}}


def configure_benchmark(parser) -> None:
    """Arguments of ``python -m thesis_lib benchmark gcn``."""
    parser.add_argument("--batch-size", type=int, default=8)
    parser.add_argument("--frames", type=int, default=128)
    parser.add_argument("--variant", default="Skeleton + IMU (Center)", help="a Table 4.1 row (V = 22 by default)")
    parser.add_argument("--steps", type=int, default=6, help="timed training steps per precision")
    parser.add_argument("--warmup", type=int, default=2)
    parser.add_argument("--threads", type=int, default=None, help="torch threads (default: torch's choice)")
    parser.add_argument("--seed", type=int, default=0)


def run_benchmark(args) -> int:
    """Print :func:`benchmark_throughput` as one JSON object."""
    import sys

    result = benchmark_throughput(batch_size=args.batch_size, frames=args.frames, variant=args.variant,
                                  steps=args.steps, warmup=args.warmup, seed=args.seed, threads=args.threads)
    json.dump(result, sys.stdout, indent=1, default=float)
    sys.stdout.write("\n")
    return 0


__all__ = ["GraphTrainConfig", "GraphDataset", "GraphDataModule", "GraphClassifier", "fit_and_test",
           "benchmark_throughput", "configure_benchmark", "run_benchmark", "PRECISIONS"]
