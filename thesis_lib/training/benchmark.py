"""Is the data pipeline the bottleneck? Training throughput fed by the DataModule vs. in memory.

The same model, optimiser and training step run twice for the same number of steps:

* **datamodule**: batches from ``SignalImageDataModule.train_dataloader()`` over uint8 signal
  images (a representation cache entry or an array), with per-sample resize, optional AIS and
  normalisation in the loader (``num_workers`` processes);
* **in-memory**: the same images converted once to a normalised float tensor, batches sliced
  from it (no loader work at all): the upper bound.

The ratio datamodule / in-memory is the pipeline efficiency (the issue's target: >= 95 %).
Run: ``python -m thesis_lib.training.benchmark --images 400 --size 64 --workers 2`` (prints JSON);
``thesis_lib.benchmark`` may expose it as ``python -m thesis_lib benchmark datamodule``.
"""

from __future__ import annotations

import argparse
import json
import sys
import time

import numpy as np
import torch

from ..models.cnn import efficientnet
from .classification import SignalImageDataModule, SignalImageDataset


def _train_steps(model, opt, batches, steps: int, warmup: int) -> float:
    """Images per second over ``steps`` training steps after ``warmup`` untimed ones."""
    model.train()
    n, t0 = 0, None
    for i, (x, y) in enumerate(batches):
        if i == warmup:
            t0 = time.perf_counter()
        loss = torch.nn.functional.cross_entropy(model(x), y)
        opt.zero_grad(set_to_none=True)
        loss.backward()
        torch.nn.utils.clip_grad_norm_(model.parameters(), 0.5)
        opt.step()
        if i >= warmup:
            n += len(y)
        if i + 1 >= warmup + steps:
            break
    return n / (time.perf_counter() - t0)


def _cycle(loader):
    while True:
        for x, y, _ in loader:
            yield x, y


def bench_datamodule(images=None, labels=None, *, n_images: int = 400, size: int = 64, num_classes: int = 27,
                     batch_size: int = 40, num_workers: int = 2, steps: int = 20, warmup: int = 3, ais: bool = True,
                     arch: str = "efficientnet_b2", threads: int | None = None, seed: int = 0) -> dict:
    """Throughput (images/s) of both feeds and their ratio; random sparse-like images by default."""
    if threads is not None:
        torch.set_num_threads(threads)
    rng = np.random.default_rng(seed)
    if images is None:
        images = np.full((n_images, size, size, 3), 255, np.uint8)
        rows = rng.integers(0, size, (n_images, size))
        images[np.arange(n_images)[:, None], rows, np.arange(size)] = rng.integers(0, 255, (n_images, size, 3))
        labels = np.arange(n_images) % num_classes
    labels = np.asarray(labels)
    augment = None
    if ais:
        from ..representations.augment import AIS

        augment = AIS(fill=255)
    idx = np.arange(len(labels))
    dm = SignalImageDataModule(images, labels, idx, [], [], batch_size=batch_size, num_workers=num_workers,
                               image_size=size, augment=augment)
    results = {}
    for feed in ("in_memory", "datamodule"):
        torch.manual_seed(seed)
        model = efficientnet(int(labels.max()) + 1, arch)
        opt = torch.optim.SGD(model.parameters(), lr=0.1, momentum=0.9)
        if feed == "in_memory":
            ds = SignalImageDataset(images, labels, idx, image_size=size)
            x_all = torch.stack([ds[i][0] for i in range(len(ds))])
            y_all = torch.as_tensor(labels)

            def batches():
                g = torch.Generator().manual_seed(seed)
                while True:
                    perm = torch.randperm(len(y_all), generator=g)
                    for b in range(0, len(perm) - batch_size + 1, batch_size):
                        j = perm[b:b + batch_size]
                        yield x_all[j], y_all[j]

            results[feed] = _train_steps(model, opt, batches(), steps, warmup)
        else:
            results[feed] = _train_steps(model, opt, _cycle(dm.train_dataloader()), steps, warmup)
    return {"images_per_s": results, "ratio": results["datamodule"] / results["in_memory"],
            "config": {"n_images": len(labels), "size": size, "batch_size": batch_size, "num_workers": num_workers,
                       "steps": steps, "warmup": warmup, "ais": ais, "arch": arch,
                       "torch_threads": torch.get_num_threads()}}


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--images", type=int, default=400)
    parser.add_argument("--size", type=int, default=64)
    parser.add_argument("--batch-size", type=int, default=40)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--steps", type=int, default=20)
    parser.add_argument("--no-ais", action="store_true")
    parser.add_argument("--arch", default="efficientnet_b2")
    parser.add_argument("--threads", type=int, default=None, help="torch threads (default: torch's choice)")
    parser.add_argument("--seed", type=int, default=0)


def run(args) -> int:
    result = bench_datamodule(n_images=args.images, size=args.size, batch_size=args.batch_size,
                              num_workers=args.workers, steps=args.steps, ais=not args.no_ais, arch=args.arch,
                              threads=args.threads, seed=args.seed)
    json.dump(result, sys.stdout, indent=1, default=float)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    configure(p)
    sys.exit(run(p.parse_args()))
