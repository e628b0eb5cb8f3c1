"""Training DETR (and the frame-wise baseline) on skeleton images of untrimmed videos (thesis Ch. 6).

Inputs are :class:`VideoImage` records: one image per whole video (time left to right, one
column per ``frames_per_px`` frames) with the video's action instances in frames. Training
draws random temporal *windows* (crops of ``window`` columns) from the images, so an epoch has
``crops_per_video`` steps' worth of crops per video instead of one whole-video image (more steps
per epoch, a fixed input length; on a CPU a whole-video encoder input exhausted memory).
An instance enters a crop's targets where at least ``min_visible`` of it lies inside, clipped to
the crop. ``window=None`` trains on whole images (the thesis's setting; batch 1).

Inference slides windows with 50 % overlap over the video, maps each window's predictions to
video frames and merges them with per-class temporal NMS (:func:`~thesis_lib.models.box_ops_1d.batched_nms`).

The loop is plain PyTorch (AdamW with DETR's two parameter groups, backbone at its own rate,
linear warm-up then constant, as the thesis used "no learning rate reduction"; gradient clipping
0.1 as DETR). Model selection is the final epoch unless the caller scores a validation split.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import asdict, dataclass, field
from typing import Callable, Sequence

import numpy as np
import torch
import torch.nn.functional as F

from ..data.pku_mmd import PKULabels
from ..models.box_ops_1d import batched_nms, se_to_cw
from ..models.detr import DETR, DetrConfig, LossWeights, SetCriterion, postprocess
from ..models.efficientnet_lite import INPUT_MEAN, INPUT_STD


@dataclass
class VideoImage:
    """A whole video's image (``H x W x 3`` uint8) and its instances (zero-based labels, frames)."""

    name: str
    image: np.ndarray
    labels: np.ndarray
    start: np.ndarray
    end: np.ndarray
    n_frames: int
    frames_per_px: float = 1.0

    @property
    def width(self) -> int:
        return int(self.image.shape[1])


@dataclass(frozen=True)
class DetectionTrainConfig:
    epochs: int = 20
    crops_per_video: int = 4
    window: int | None = 512  # columns per crop; None: whole images
    batch_size: int = 8
    lr: float = 1e-4
    lr_backbone: float = 1e-5
    weight_decay: float = 1e-4
    warmup_steps: int = 100
    grad_clip: float = 0.1
    min_visible: float = 0.5
    nms_iou: float = 0.5
    seed: int = 0
    device: str = "cpu"

    def to_dict(self) -> dict:
        return asdict(self)


def _normalise(batch: np.ndarray, device) -> torch.Tensor:
    """``B x H x W x 3`` uint8 -> ``B x 3 x H x W`` floats, normalised as Lite's ImageNet weights expect."""
    x = torch.from_numpy(np.ascontiguousarray(batch)).to(device).permute(0, 3, 1, 2).float() / 255.0
    mean = torch.tensor(INPUT_MEAN, device=device)[:, None, None]
    std = torch.tensor(INPUT_STD, device=device)[:, None, None]
    return (x - mean) / std


def crop_targets(video: VideoImage, x0: int, length: int, min_visible: float) -> dict:
    """Labels and (centre, width) segments, normalised to the crop, of the instances visible in it."""
    s = np.minimum(video.start, video.end) / video.frames_per_px
    e = np.maximum(video.start, video.end) / video.frames_per_px
    cs, ce = np.clip(s, x0, x0 + length), np.clip(e, x0, x0 + length)
    keep = (ce - cs) >= min_visible * np.maximum(e - s, 1e-6)
    keep &= ce > cs
    se = torch.as_tensor(np.stack([(cs[keep] - x0) / length, (ce[keep] - x0) / length], -1), dtype=torch.float32)
    return {"labels": torch.as_tensor(video.labels[keep], dtype=torch.int64), "segments": se_to_cw(se.reshape(-1, 2))}


def _pad(image: np.ndarray, width: int) -> tuple[np.ndarray, np.ndarray]:
    """Right-pad an image with zeros to ``width`` columns; the column mask (True = padding)."""
    mask = np.zeros(width, dtype=bool)
    if image.shape[1] < width:
        mask[image.shape[1]:] = True
        image = np.pad(image, ((0, 0), (0, width - image.shape[1]), (0, 0)))
    return image, mask


def sample_crops(videos: Sequence[VideoImage], cfg: DetectionTrainConfig, rng: np.random.Generator):
    """One epoch of batches ``(images uint8 B x H x L x 3, masks B x L, targets)``."""
    order = np.repeat(np.arange(len(videos)), cfg.crops_per_video if cfg.window else 1)
    rng.shuffle(order)
    bs = cfg.batch_size if cfg.window else 1
    for i in range(0, len(order), bs):
        imgs, masks, targets = [], [], []
        for j in order[i:i + bs]:
            v = videos[int(j)]
            length = cfg.window or v.width
            x0 = int(rng.integers(0, max(v.width - length, 0) + 1))
            img, mask = _pad(v.image[:, x0:x0 + length], length)
            imgs.append(img)
            masks.append(mask)
            targets.append(crop_targets(v, x0, length, cfg.min_visible))
        yield np.stack(imgs), np.stack(masks), targets


def _optimizer(model, cfg: DetectionTrainConfig, groups=None):
    groups = groups if groups is not None else [{"params": [p for p in model.parameters() if p.requires_grad],
                                                  "lr": cfg.lr, "weight_decay": cfg.weight_decay}]
    opt = torch.optim.AdamW(groups)
    warm = max(int(cfg.warmup_steps), 0)
    sched = torch.optim.lr_scheduler.LambdaLR(opt, lambda step: min(1.0, (step + 1) / warm) if warm else 1.0)
    return opt, sched


@dataclass
class FitResult:
    history: list[dict] = field(default_factory=list)  # per epoch: mean losses, seconds
    steps: int = 0
    seconds: float = 0.0
    images_per_s: float = 0.0


def fit_detr(model: DETR, videos: Sequence[VideoImage], cfg: DetectionTrainConfig, *,
             weights: LossWeights = LossWeights(),
             on_epoch: Callable[[int, dict], None] | None = None) -> FitResult:
    """Train ``model`` on random crops of ``videos`` for ``cfg.epochs`` epochs (final-epoch weights)."""
    torch.manual_seed(cfg.seed)
    rng = np.random.default_rng(cfg.seed)
    device = torch.device(cfg.device)
    model.to(device).train()
    criterion = SetCriterion(model.config.num_classes, weights).to(device)
    opt, sched = _optimizer(model, cfg, model.parameter_groups(cfg.lr, cfg.lr_backbone, cfg.weight_decay))
    result, t_start, n_images = FitResult(), time.perf_counter(), 0
    for epoch in range(cfg.epochs):
        t0, sums, n = time.perf_counter(), {}, 0
        for imgs, masks, targets in sample_crops(videos, cfg, rng):
            targets = [{k: v.to(device) for k, v in t.items()} for t in targets]
            out = model(_normalise(imgs, device), torch.from_numpy(masks).to(device), targets)
            losses = criterion(out, targets)
            opt.zero_grad(set_to_none=True)
            losses["loss"].backward()
            if cfg.grad_clip:
                torch.nn.utils.clip_grad_norm_(model.parameters(), cfg.grad_clip)
            opt.step()
            sched.step()
            for k, v in losses.items():
                sums[k] = sums.get(k, 0.0) + float(v.detach())
            n += 1
            n_images += len(imgs)
            result.steps += 1
        row = {"epoch": epoch + 1, **{k: v / max(n, 1) for k, v in sums.items()}, "seconds": time.perf_counter() - t0}
        result.history.append(row)
        if on_epoch is not None:
            on_epoch(epoch, row)
    result.seconds = time.perf_counter() - t_start
    result.images_per_s = n_images / result.seconds if result.seconds > 0 else 0.0
    return result


def windows(width: int, window: int | None, overlap: float = 0.5) -> list[int]:
    """Left edges of the inference windows covering ``width`` columns (the last one flush right)."""
    if window is None or width <= window:
        return [0]
    step = max(1, int(round(window * (1 - overlap))))
    starts = list(range(0, width - window + 1, step))
    if starts[-1] != width - window:
        starts.append(width - window)
    return starts


@torch.no_grad()
def predict_detr(model: DETR, video: VideoImage, window: int | None, *, nms_iou: float = 0.5,
                 batch_size: int = 8, min_score: float = 0.0) -> PKULabels:
    """Segments of one video in frames (``label, start, end, confidence``; labels zero-based)."""
    model.eval()
    device = next(model.parameters()).device
    length = window or video.width
    starts = windows(video.width, window)
    labels, scores, segs = [], [], []
    for i in range(0, len(starts), batch_size):
        chunk = starts[i:i + batch_size]
        crops = [_pad(video.image[:, x0:x0 + length], length) for x0 in chunk]
        out = model(_normalise(np.stack([c[0] for c in crops]), device),
                    torch.from_numpy(np.stack([c[1] for c in crops])).to(device))
        for x0, p in zip(chunk, postprocess(out)):
            labels.append(p["labels"].cpu())
            scores.append(p["scores"].cpu())
            segs.append(p["segments"].cpu() * length + x0)
    lab, sc, se = torch.cat(labels), torch.cat(scores), torch.cat(segs)
    se = se.clamp(0, video.width)
    keep = (sc >= min_score) & (se[:, 1] > se[:, 0])
    lab, sc, se = lab[keep], sc[keep], se[keep]
    if len(starts) > 1 and len(lab):
        k = batched_nms(se, sc, lab, nms_iou)
        lab, sc, se = lab[k], sc[k], se[k]
    frames = (se.double() * video.frames_per_px).numpy()
    return PKULabels(video=video.name, label=lab.numpy().astype(np.int64), start=np.rint(frames[:, 0]),
                     end=np.rint(frames[:, 1]), confidence=sc.double().numpy(), source="prediction")


def predict_all(predict: Callable[[VideoImage], PKULabels], videos: Sequence[VideoImage]) -> dict[str, PKULabels]:
    return {v.name: predict(v) for v in videos}


def ground_truth(videos: Sequence[VideoImage]) -> dict[str, PKULabels]:
    return {v.name: PKULabels(v.name, v.labels, v.start, v.end, np.ones(len(v.labels)), "ground truth") for v in videos}


# --------------------------------------------------------------------------- frame-wise baseline

def frame_targets(video: VideoImage, x0: int, length: int, num_classes: int) -> np.ndarray:
    """Per column of a crop: the action class covering it, or ``num_classes`` (background)."""
    y = np.full(length, num_classes, dtype=np.int64)
    for c, s, e in zip(video.labels, video.start, video.end):
        a = int(np.floor(min(s, e) / video.frames_per_px)) - x0
        b = int(np.ceil(max(s, e) / video.frames_per_px)) - x0
        y[max(a, 0):max(min(b, length), 0)] = c
    return y


def fit_framewise(model, videos: Sequence[VideoImage], cfg: DetectionTrainConfig,
                  on_epoch: Callable[[int, dict], None] | None = None) -> FitResult:
    """Train a frame classifier (``B x C x L`` columns -> ``B x (K+1) x L``) on random crops, per-column CE."""
    torch.manual_seed(cfg.seed)
    rng = np.random.default_rng(cfg.seed)
    device = torch.device(cfg.device)
    model.to(device).train()
    opt, sched = _optimizer(model, cfg)
    result, t_start = FitResult(), time.perf_counter()
    k = model.num_classes
    for epoch in range(cfg.epochs):
        t0, total, n = time.perf_counter(), 0.0, 0
        order = np.repeat(np.arange(len(videos)), cfg.crops_per_video)
        rng.shuffle(order)
        for i in range(0, len(order), cfg.batch_size):
            xs, ys = [], []
            for j in order[i:i + cfg.batch_size]:
                v = videos[int(j)]
                length = cfg.window or v.width
                x0 = int(rng.integers(0, max(v.width - length, 0) + 1))
                img, _ = _pad(v.image[:, x0:x0 + length], length)
                xs.append(img)
                y = frame_targets(v, x0, length, k)
                y[v.width - x0:] = -100  # padding is ignored
                ys.append(y)
            x = columns(np.stack(xs), device)
            loss = F.cross_entropy(model(x), torch.from_numpy(np.stack(ys)).to(device), ignore_index=-100)
            opt.zero_grad(set_to_none=True)
            loss.backward()
            opt.step()
            sched.step()
            total, n = total + float(loss.detach()), n + 1
            result.steps += 1
        row = {"epoch": epoch + 1, "loss": total / max(n, 1), "seconds": time.perf_counter() - t0}
        result.history.append(row)
        if on_epoch is not None:
            on_epoch(epoch, row)
    result.seconds = time.perf_counter() - t_start
    return result


def columns(batch: np.ndarray, device) -> torch.Tensor:
    """``B x H x W x 3`` uint8 images -> ``B x 3H x W`` per-column feature vectors in [-1, 1]."""
    x = torch.from_numpy(np.ascontiguousarray(batch)).to(device).float() / 127.5 - 1.0
    b, h, w, c = x.shape
    return x.permute(0, 3, 1, 2).reshape(b, c * h, w)


def runs_to_segments(pred: np.ndarray, prob: np.ndarray, background: int, min_len: int = 1):
    """Segments from runs of equal non-background labels: (label, start, end, mean probability)."""
    out = []
    change = np.flatnonzero(np.diff(pred)) + 1
    bounds = np.concatenate([[0], change, [len(pred)]])
    for a, b in zip(bounds[:-1], bounds[1:]):
        c = int(pred[a])
        if c != background and b - a >= min_len:
            out.append((c, a, b, float(prob[a:b, c].mean())))
    return out


@torch.no_grad()
def predict_framewise(model, video: VideoImage, *, smooth: int = 9, min_len: int = 3) -> PKULabels:
    """Frame labels (probabilities averaged over ``smooth`` columns), then runs -> segments."""
    model.eval()
    device = next(model.parameters()).device
    logits = model(columns(video.image[None], device))[0]  # (K+1) x W
    prob = logits.softmax(0)
    if smooth > 1:
        prob = F.avg_pool1d(prob[None], smooth, 1, smooth // 2, count_include_pad=False)[0][:, :video.width]
    prob = prob.T.cpu().numpy()
    segs = runs_to_segments(prob.argmax(1), prob, model.num_classes, min_len)
    arr = np.asarray(segs, dtype=np.float64).reshape(-1, 4)
    f = video.frames_per_px
    return PKULabels(video.name, arr[:, 0].astype(np.int64), np.rint(arr[:, 1] * f), np.rint(arr[:, 2] * f),
                     arr[:, 3], "prediction")


# --------------------------------------------------------------------------- checkpoints

def save_checkpoint(path, model: DETR, *, representation: dict, height: int, frames_per_px: float,
                    window: int | None, nms_iou: float, extra: dict | None = None, half: bool = False) -> None:
    """Weights and everything :mod:`thesis_lib.segment` needs to rebuild the input (plain types only,
    so ``torch.load(weights_only=True)`` reads it). ``half`` stores floating weights in fp16 (half the
    size, for a committed checkpoint); :func:`load_checkpoint` casts them back to the model's fp32."""
    state = {k: v.half() if half and v.is_floating_point() else v for k, v in model.state_dict().items()}
    torch.save({"state_dict": state, "config": model.config.to_dict(), "representation": dict(representation),
                "height": int(height), "frames_per_px": float(frames_per_px), "window": window,
                "nms_iou": float(nms_iou), "extra": dict(extra or {})}, path)


def load_checkpoint(path) -> tuple[DETR, dict]:
    ckpt = torch.load(path, map_location="cpu", weights_only=True)
    if not isinstance(ckpt, dict) or "state_dict" not in ckpt or "config" not in ckpt:
        raise ValueError(f"{path}: not a DETR segmentation checkpoint (no state_dict/config)")
    config = DetrConfig(**{**ckpt["config"], "pretrained": False})  # the weights come from the checkpoint
    model = DETR(config)
    model.load_state_dict(ckpt["state_dict"])
    model.eval()
    return model, ckpt


# --------------------------------------------------------------------------- benchmark

def benchmark_throughput(*, backbone: str = "lite0", height: int = 64, window: int = 512, batch_size: int = 8,
                         steps: int = 5, d_model: int = 128, layers: int = 3, queries: int = 20,
                         threads: int | None = None, seed: int = 0) -> dict:
    """Training images (crops) per second (wall and process CPU time) of one DETR configuration on random images."""
    if threads:
        torch.set_num_threads(int(threads))
    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    cfg = DetrConfig(num_classes=51, num_queries=queries, d_model=d_model, nheads=8, enc_layers=layers,
                     dec_layers=layers, dim_feedforward=4 * d_model, backbone=backbone, pretrained=False)
    model = DETR(cfg)
    frames = window * 4
    videos = [VideoImage(f"rand{i}", rng.integers(0, 256, (height, frames, 3), dtype=np.uint8),
                         rng.integers(0, 51, 8), np.arange(8) * frames // 8, np.arange(8) * frames // 8 + frames // 10,
                         frames) for i in range(batch_size)]
    tc = DetectionTrainConfig(epochs=1, crops_per_video=1, window=window, batch_size=batch_size, warmup_steps=0)
    fit_detr(model, videos, tc)  # warm-up
    t0, c0 = time.perf_counter(), time.process_time()
    for _ in range(steps):
        fit_detr(model, videos, tc)
    dt, cpu = time.perf_counter() - t0, time.process_time() - c0
    return {"backbone": backbone, "image": [height, window], "batch_size": batch_size, "d_model": d_model,
            "layers": layers, "queries": queries, "steps": steps, "images_per_s": steps * batch_size / dt,
            # per second of this process's CPU time: comparable on a shared, loaded machine
            "images_per_cpu_s": steps * batch_size / cpu,
            "threads": torch.get_num_threads(), "data": "random images"}


def configure_benchmark(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--backbone", default="lite0", choices=["small", "lite0", "lite1", "lite2"])
    parser.add_argument("--height", type=int, default=64)
    parser.add_argument("--window", type=int, default=512)
    parser.add_argument("--batch-size", type=int, default=8)
    parser.add_argument("--steps", type=int, default=5)
    parser.add_argument("--d-model", type=int, default=128)
    parser.add_argument("--layers", type=int, default=3)
    parser.add_argument("--queries", type=int, default=20)
    parser.add_argument("--threads", type=int, default=None)


def run_benchmark(args) -> int:
    res = benchmark_throughput(backbone=args.backbone, height=args.height, window=args.window,
                               batch_size=args.batch_size, steps=args.steps, d_model=args.d_model,
                               layers=args.layers, queries=args.queries, threads=args.threads)
    json.dump(res, sys.stdout, indent=1)
    sys.stdout.write("\n")
    return 0


__all__ = ["VideoImage", "DetectionTrainConfig", "FitResult", "crop_targets", "sample_crops", "fit_detr", "windows",
           "predict_detr", "predict_all", "ground_truth", "frame_targets", "fit_framewise", "columns",
           "runs_to_segments", "predict_framewise", "save_checkpoint", "load_checkpoint", "benchmark_throughput",
           "configure_benchmark", "run_benchmark"]
