"""``python -m thesis_lib benchmark representations|cache``: timings as one JSON object on stdout.

``representations`` renders NTU-sized inputs (2 persons x 25 joints x 3 axes x 100 frames, i.e.
50 joints x 3 axes, 150 signals) with every representation on one core and, in the same run, a
straightforward matplotlib renderer of the sparse specification (one ``plot`` call per 5-frame
segment of each signal with rising alpha, 500 x 500 px, the public code's approach); it prints
each representation's ``samples_per_s``, the matplotlib renderer's ``samples_per_s`` and
``sparse_speedup_vs_matplotlib`` (sparse at the same 500 x 500 size).

``cache`` builds a :class:`~thesis_lib.representations.cache.RepresentationCache` entry of
``--samples`` lazily generated NTU-sized random-walk skeletons (114,480 = NTU RGB+D 120) with
``--workers`` processes and prints wall time, throughput, peak resident memory (parent and
workers, from ``getrusage``) and bytes on disk.

The inputs are random walks (synthetic); only speed is measured here. The matplotlib renderer is
a reference for timing and lives here, never in the library's hot path.
"""

from __future__ import annotations

import json
import os
import resource
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from thesis_lib.data.sample import SKELETON_AXES, Sample

NTU_SHAPE = (2, 100, 25, 3)  # persons, frames, joints, coordinates


class RandomWalkSkeletons:
    """A lazy, indexable dataset of NTU-sized random-walk skeletons (sample i from seed [seed, i])."""

    def __init__(self, n: int, seed: int = 0, shape: tuple[int, int, int, int] = NTU_SHAPE, n_classes: int = 120):
        self.n, self.seed, self.shape, self.n_classes = int(n), int(seed), shape, n_classes

    def __len__(self) -> int:
        return self.n

    def __getitem__(self, i: int) -> Sample:
        if not 0 <= i < self.n:
            raise IndexError(i)
        rng = np.random.default_rng([self.seed, i])
        x = np.cumsum(rng.normal(scale=0.01, size=self.shape), axis=1) + rng.normal(scale=0.3, size=(self.shape[0], 1) + self.shape[2:])
        return Sample(x.astype(np.float32), SKELETON_AXES, "skeleton", label=i % self.n_classes, layout="ntu25",
                      subject=1 + i % 106, setup=1 + i % 32, camera=1 + i % 3, replication=1 + i % 2,
                      source="synthetic:random_walk", extra={"name": f"rw{i:06d}"})


def matplotlib_sparse(sample: Sample, size: int = 500, segment: int = 5, linewidth: float = 1.0) -> np.ndarray:
    """The reference renderer: the sparse specification drawn with one matplotlib line per segment."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from thesis_lib.representations._common import signal_matrix
    from thesis_lib.representations.reduction import reduce_signals
    from thesis_lib.representations.sparse import signal_colors

    s = reduce_signals(signal_matrix(sample))
    t, n = s.shape
    colors = signal_colors(n) / 255.0
    fig = Figure(figsize=(size / 100, size / 100), dpi=100)
    canvas = FigureCanvasAgg(fig)
    ax = fig.add_axes((0, 0, 1, 1))
    ax.axis("off")
    ax.margins(0)
    for j in range(n):
        alpha = 0.1
        for i in range(0, t - 1, segment):
            alpha = min(alpha + segment / t, 1.0)
            ax.plot(range(i, min(i + segment + 1, t)), s[i:i + segment + 1, j], "-", linewidth=linewidth,
                    color=colors[j], alpha=alpha)
    canvas.draw()
    return np.asarray(canvas.buffer_rgba())[..., :3].copy()


#: kind -> parameters timed (sparse at the matplotlib renderer's 500 x 500 and at the default size)
TIMED = {
    "sparse": {"height": 500, "width": 500},
    "sparse_224": {"height": 224, "width": 224},
    "dense": {},
    "skeleton_dml": {},
    "tssi": {},
    "skepxels": {},
    "skelemotion_magnitude": {},
    "skelemotion_orientation": {},
    "skelemotion_fusion": {},
    "segmentation": {},
}


def _rate(fn, samples, min_seconds: float) -> float:
    fn(samples[0])  # warm-up (imports, caches)
    done, start = 0, time.perf_counter()
    while True:
        for s in samples:
            fn(s)
        done += len(samples)
        elapsed = time.perf_counter() - start
        if elapsed >= min_seconds:
            return done / elapsed


def bench_representations(n: int = 20, n_matplotlib: int = 2, seed: int = 0, min_seconds: float = 0.5) -> dict:
    import cv2

    from thesis_lib.representations import render

    cv2.setNumThreads(1)
    data = RandomWalkSkeletons(n, seed)
    samples = [data[i] for i in range(n)]
    out = {"input": {"shape_MxTxVxC": list(NTU_SHAPE), "signals": NTU_SHAPE[0] * NTU_SHAPE[2] * NTU_SHAPE[3],
                     "frames": NTU_SHAPE[1], "data": "synthetic random walks", "cores": 1,
                     "cpu_count": os.cpu_count()},
           "representations": {}}
    for name, params in TIMED.items():
        kind = name.split("_224")[0]
        rate = _rate(lambda s: render(kind, s, **params), samples, min_seconds)
        shape = list(render(kind, samples[0], **params).shape)
        out["representations"][name] = {"kind": kind, "params": params, "shape": shape, "samples_per_s": rate}
    ref = samples[:max(1, n_matplotlib)]
    start = time.perf_counter()
    for s in ref:
        matplotlib_sparse(s)
    mpl = len(ref) / (time.perf_counter() - start)
    out["matplotlib_reference"] = {"samples_per_s": mpl, "size": [500, 500], "segment_frames": 5,
                                   "timed_samples": len(ref)}
    out["sparse_speedup_vs_matplotlib"] = out["representations"]["sparse"]["samples_per_s"] / mpl
    return out


def _dir_bytes(path: Path) -> int:
    return sum(p.stat().st_size for p in path.rglob("*") if p.is_file())


def bench_cache(n: int, kind: str, workers: int, root: str | None, seed: int = 0, progress: bool = True,
                params: dict | None = None) -> dict:
    from thesis_lib.representations.cache import RepresentationCache

    base = Path(root) if root else Path(tempfile.mkdtemp(prefix="repr_cache_bench_"))
    data = RandomWalkSkeletons(n, seed)
    cache = RepresentationCache(base)
    params = dict(params or {})
    start = time.perf_counter()
    entry = cache.build(data, kind, params, f"synthetic/random_walk/seed={seed}/n={n}", workers=workers,
                        progress=progress)
    wall = time.perf_counter() - start
    probe = entry[len(entry) - 1]
    self_kb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    child_kb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    return {"samples": n, "kind": kind, "params": params, "workers": workers, "wall_s": wall,
            "samples_per_s": n / wall if wall > 0 else None, "peak_rss_parent_mb": self_kb / 1024,
            "peak_rss_largest_worker_mb": child_kb / 1024, "disk_bytes": _dir_bytes(entry.path),
            "image_shape": list(probe.shape), "path": str(entry.path), "cpu_count": os.cpu_count(),
            "data": "synthetic random walks"}


def _add_common(parser) -> None:
    parser.add_argument("--samples", type=int, default=None,
                        help="representations: distinct inputs timed (default 20); cache: samples (default 2000)")
    parser.add_argument("--matplotlib-samples", type=int, default=2, help="samples timed with matplotlib")
    parser.add_argument("--min-seconds", type=float, default=0.5, help="minimum timing per representation")
    parser.add_argument("--kind", default="dense", help="cache: the representation")
    parser.add_argument("--param", action="append", default=[], metavar="KEY=VALUE", help="cache: parameters")
    parser.add_argument("--workers", type=int, default=2, help="cache: worker processes")
    parser.add_argument("--root", default=None, help="cache: folder (default: a new temporary folder)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--no-progress", action="store_true")


def configure(parser) -> None:
    sub = parser.add_subparsers(dest="target", required=True, metavar="TARGET")
    _add_common(sub.add_parser("representations", help="samples/s of every representation vs. a matplotlib renderer"))
    _add_common(sub.add_parser("cache", help="build a representation cache: wall time, peak memory, disk"))
    from thesis_lib.training import benchmark as training_benchmark

    training_benchmark.configure(sub.add_parser(
        "datamodule", help="EfficientNet-B2 training throughput fed by the DataModule vs. in-memory tensors"))
    from thesis_lib import benchmark_segmentation

    benchmark_segmentation.configure(sub.add_parser(
        "segmentation", help="PKU-MMD scorer: vectorised vs. the direct port of evaluate.py, on all label files"))
    from thesis_lib.training import graph as graph_training

    graph_training.configure_benchmark(sub.add_parser(
        "gcn", help="Fusion-GCN AGCN training throughput (sequences/s), fp32 and bf16 autocast"))
    from thesis_lib.training import metric_learning

    metric_learning.configure_benchmark(sub.add_parser(
        "dml", help="SL-DML/Skeleton-DML embedder training throughput (images/s, ResNet-18, 64 px, batch 32)"))
    from thesis_lib.training import detection

    detection.configure_benchmark(sub.add_parser(
        "detr", help="DETR segmentation training throughput (images/s, random skeleton-image crops)"))


def cpu_precision(sequences_per_s: dict[str, float]) -> dict:
    """What this CPU offers bf16 autocast, beside the precision a throughput run measured faster.

    oneDNN runs bf16 natively only on CPUs with bf16 instructions (AVX-512-BF16, AMX); elsewhere it
    emulates them. bf16 vs fp32 sequences/s of the AGCN at batch 8 measured 10.6 vs 7.1 at T = 128 on
    the machine whose timings params/03_fusion_gcn.yaml gives, but 0.55 vs 6.2 at T = 64 (``benchmark
    gcn --frames 64 --threads 2``) on an AVX2-only AMD EPYC without them, where notebook 03's
    ``precision: bf16-mixed`` makes a run about 11x slower than fp32.
    """
    import torch

    return {"capability": torch.backends.cpu.get_cpu_capability(),
            "native_bf16": bool(torch.ops.mkldnn._is_mkldnn_bf16_supported()),
            "faster": max(sequences_per_s, key=sequences_per_s.get)}


def run(args) -> int:
    if args.target == "datamodule":
        from thesis_lib.training import benchmark as training_benchmark

        return training_benchmark.run(args)
    if args.target == "gcn":
        from thesis_lib.training import graph as graph_training

        result = graph_training.benchmark_throughput(batch_size=args.batch_size, frames=args.frames,
                                                     variant=args.variant, steps=args.steps, warmup=args.warmup,
                                                     seed=args.seed, threads=args.threads)
        result["cpu"] = cpu_precision(result["sequences_per_s"])
        json.dump(result, sys.stdout, indent=1, default=float)
        sys.stdout.write("\n")
        return 0
    if args.target == "dml":
        from thesis_lib.training import metric_learning

        return metric_learning.run_benchmark(args)
    if args.target == "detr":
        from thesis_lib.training import detection

        return detection.run_benchmark(args)
    if args.target == "segmentation":
        from thesis_lib import benchmark_segmentation

        return benchmark_segmentation.run(args)
    if args.target == "representations":
        result = bench_representations(args.samples or 20, args.matplotlib_samples, args.seed, args.min_seconds)
    else:
        from thesis_lib.representations.cli import parse_params

        result = bench_cache(args.samples or 2000, args.kind, args.workers, args.root, args.seed,
                             progress=not args.no_progress, params=parse_params(args.param))
    json.dump(result, sys.stdout, indent=1, default=float)
    sys.stdout.write("\n")
    return 0
