"""Chapter 6: action segmentation as detection, DETR on skeleton images of PKU-MMD (Tables 6.1-6.6).

One row of Tables 6.1-6.5 is one representation (§6.3.2: normalisation, features, coordinate
encoding, k-fold stacking, joint order, second skeleton), trained and scored on the cross-view
protocol. :class:`SegmentationRow` maps a row name of ``params/thesis_tables.yaml`` to its
representation parameters; Table 6.2 has two encodings per row, so two specs share a row name
and differ in their column ``prefix``. Rows that are the same representation (6.1 3×RGB = 6.2
"Kinect v2, raw values" 3×RGB, 6.3 p = 6.2 "TSSI, nRM" 3×RGB, 6.5 TSSI 4×RGB pa = 6.4 4×pa)
are trained once and written to every row (the thesis prints equal numbers there).

The protocol is :func:`thesis_lib.data.pku_mmd_videos.subset_protocol`: the official split over
the videos present, titled "PKU-MMD cross-view (available subset)" unless the whole release is
there. Scores are the official scorer's (:func:`thesis_lib.metrics.segmentation.evaluate`):
``mAP_action`` divides by the script's 52 class slots, so on a subset with k test classes it
cannot exceed k/52; ``mAP_action_present`` (mean over the classes present) is shown beside it.
The image heights of Tables 6.3/6.5 are ``property`` cells of notebook 01
(:mod:`.image_heights`), not written here.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace
from typing import Callable, Sequence

import numpy as np

from ..data.pku_mmd import PKULabels
from ..data.pku_mmd_videos import Video
from ..data.sample import Sample
from ..training.detection import DetectionTrainConfig, FitResult, VideoImage
from .base import Cell, RowSpec, percent

METRICS = ("mAP_action", "mAP_video")


@dataclass(frozen=True)
class SegmentationRow(RowSpec):
    """One cell group of Tables 6.1-6.5: a representation and the column prefix it fills."""

    normalization: str = "nRM"
    features: str = "p"
    encoding: str = "RGB"
    k: int = 3
    order: str = "tssi"
    second: str = "none"
    prefix: str = ""  # "3×RGB " / "grayC " (Table 6.2), "nRM TSSI 3×RGB " (Table 6.3)

    def representation(self) -> dict:
        """Parameters of :func:`thesis_lib.representations.segmentation.render`."""
        return {"normalization": self.normalization, "features": self.features, "encoding": self.encoding,
                "k": self.k, "order": self.order, "second": self.second}

    @property
    def key(self) -> tuple:
        return tuple(sorted(self.representation().items()))

    @property
    def label(self) -> str:
        order = "TSSI" if self.order == "tssi" else "Kinect v2"
        enc = self.encoding if self.encoding in ("sparse",) else f"{self.k}×{self.encoding}"
        sec = "" if self.second == "none" else f" {self.second}"
        return f"{self.normalization} {order} {enc} {self.features}{sec}"

    def columns(self) -> dict[str, str]:
        return {f"{self.prefix}{m}": m for m in METRICS}


def _r(table, row, prefix="", **rep) -> SegmentationRow:
    return SegmentationRow(table, row, prefix=prefix, **rep)


_RAW = dict(normalization="raw", order="file", features="p")
_NRM = dict(normalization="nRM", order="tssi")
TABLE_ROWS: dict[str, tuple[SegmentationRow, ...]] = {
    "6.1": (_r("6.1", "RGB", encoding="RGB", k=1, **_RAW), _r("6.1", "grayC", encoding="grayC", k=1, **_RAW),
            _r("6.1", "grayJ", encoding="grayJ", k=1, **_RAW), _r("6.1", "3×RGB", encoding="RGB", k=3, **_RAW)),
    "6.2": tuple(_r("6.2", f"{'Kinect v2' if order == 'file' else 'TSSI'}, {'raw values' if norm == 'raw' else norm}",
                    f"{enc_name} ", normalization=norm, order=order, features="p", encoding=enc, k=k)
                 for order, norms in (("file", ("raw", "nP", "nPM", "nRM")), ("tssi", ("nP", "nRM")))
                 for norm in norms for enc_name, enc, k in (("3×RGB", "RGB", 3), ("grayC", "grayC", 1))),
    "6.3": tuple(_r("6.3", f, "nRM TSSI 3×RGB ", features=f, encoding="RGB", k=3, **_NRM)
                 for f in ("p", "v", "a", "A", "pv", "pva", "pvaA")),
    "6.4": (_r("6.4", "4×pa", features="pa", k=4, **_NRM), _r("6.4", "2×pa both", features="pa", k=2, second="both", **_NRM),
            _r("6.4", "hybrid", features="pa", k=2, second="hybrid", **_NRM)),
    "6.5": (_r("6.5", "sparse p", features="p", encoding="sparse", k=1, **_NRM),
            _r("6.5", "sparse pa", features="pa", encoding="sparse", k=1, **_NRM),
            _r("6.5", "TSSI 6×RGB p", features="p", k=6, **_NRM), _r("6.5", "TSSI 4×RGB pa", features="pa", k=4, **_NRM)),
}

#: Table 6.6's "ours" rows repeat mAP_video of a Table 6.3 / 6.4 row (as the thesis does).
SUMMARY_6_6 = {"nRM TSSI 3×RGB pva (ours)": ("6.3", "pva"), "nRM TSSI 2×RGB pa both (ours)": ("6.4", "2×pa both")}
COLUMN_6_6 = "mAP @ ω = 0.5"
#: the headline rows (trained longer in the CPU profile)
HEADLINE = (("6.3", "pva"), ("6.4", "2×pa both"))
FRAMEWISE_ROW = "Frame-wise TCN baseline (not in the thesis)"


ROW_SETS = ("headline", "ablation")


def rows_of(tables: Sequence[str], rows: str | None = None) -> list[SegmentationRow]:
    """The specs of ``tables``; ``rows="headline"`` keeps the :data:`HEADLINE` rows only,
    ``"ablation"`` every other one (so that a profile can give the longer headline runs a part of
    their own), ``None`` all."""
    if rows is not None and rows not in ROW_SETS:
        raise ValueError(f"rows must be None or one of {ROW_SETS}, not {rows!r}")
    specs = [spec for t in tables for spec in TABLE_ROWS[t]]
    if rows is None:
        return specs
    return [s for s in specs if ((s.table, s.row) in HEADLINE) == (rows == "headline")]


def unique_representations(specs: Sequence[SegmentationRow]) -> dict[tuple, list[SegmentationRow]]:
    """Representation key -> the specs it serves, in first-seen order (each trained once)."""
    out: dict[tuple, list[SegmentationRow]] = {}
    for s in specs:
        out.setdefault(s.key, []).append(s)
    return out


# --------------------------------------------------------------------------- images

def render_video(sample: Sample, labels: PKULabels, representation: dict, *, height: int,
                 frames_per_px: float = 1.0, sparse_height: int = 420) -> VideoImage:
    """One whole video as an image: the representation, ``ceil(T / frames_per_px)`` columns, resized to ``height`` rows."""
    import cv2

    from ..representations.segmentation import render

    t = sample.data.shape[1]
    width = max(1, int(np.ceil(t / frames_per_px)))
    img = render(sample, width=width if width != t else None, sparse_height=sparse_height, **representation)
    if img.shape[0] != height:
        img = cv2.resize(img, (img.shape[1], int(height)), interpolation=cv2.INTER_AREA)
    return VideoImage(labels.video, np.ascontiguousarray(img), np.asarray(labels.label), np.asarray(labels.start, float),
                      np.asarray(labels.end, float), t, t / width)


def render_videos(videos: Sequence[Video], samples: dict[str, Sample], representation: dict, **kw) -> list[VideoImage]:
    return [render_video(samples[v.name], v.labels, representation, **kw) for v in videos]


# --------------------------------------------------------------------------- one run

@dataclass(frozen=True)
class Settings:
    """What a profile fixes for every row: image size, model, training, scoring."""

    height: int = 64
    frames_per_px: float = 2.0
    model: dict = field(default_factory=dict)  # DetrConfig fields
    train: DetectionTrainConfig = DetectionTrainConfig()
    headline_epochs: int | None = None  # epochs for HEADLINE rows (None: train.epochs)
    loss: dict = field(default_factory=dict)  # LossWeights fields
    theta: float = 0.5

    def for_spec(self, spec: SegmentationRow) -> "Settings":
        if self.headline_epochs and (spec.table, spec.row) in HEADLINE:
            return replace(self, train=replace(self.train, epochs=int(self.headline_epochs)))
        return self


@dataclass
class RunResult:
    label: str
    metrics: dict  # the scorer's dict
    predictions: dict[str, PKULabels]
    fit: FitResult
    seconds: float
    epochs: int
    model: object = None

    def value(self, metric: str) -> float:
        return float(self.metrics[metric])


def score(ground: dict[str, PKULabels], predictions: dict[str, PKULabels], theta: float = 0.5) -> dict:
    from ..metrics.segmentation import evaluate

    return evaluate(ground, predictions, theta)


def run_detr(train: Sequence[VideoImage], test: Sequence[VideoImage], settings: Settings, *, label: str = "",
             num_classes: int = 51, on_epoch: Callable | None = None, keep_model: bool = False) -> RunResult:
    """Train DETR on ``train`` (final epoch) and score it once on ``test``."""
    import torch

    from ..models.detr import DETR, DetrConfig, LossWeights
    from ..training.detection import fit_detr, ground_truth, predict_detr

    t0 = time.perf_counter()
    torch.manual_seed(settings.train.seed)
    model = DETR(DetrConfig(**{**settings.model, "num_classes": num_classes}))
    fit = fit_detr(model, train, settings.train, weights=LossWeights(**settings.loss), on_epoch=on_epoch)
    preds = {v.name: predict_detr(model, v, settings.train.window, nms_iou=settings.train.nms_iou) for v in test}
    metrics = score(ground_truth(test), preds, settings.theta)
    return RunResult(label, metrics, preds, fit, time.perf_counter() - t0, settings.train.epochs,
                     model if keep_model else None)


def run_framewise(train: Sequence[VideoImage], test: Sequence[VideoImage], settings: Settings, *, num_classes: int = 51,
                  hidden: int = 64, layers: int = 6, label: str = FRAMEWISE_ROW) -> RunResult:
    """The frame-wise TCN baseline on the same images and crops (segments from label runs)."""
    import torch

    from ..models.framewise_tcn import FramewiseTCN
    from ..training.detection import fit_framewise, ground_truth, predict_framewise

    t0 = time.perf_counter()
    torch.manual_seed(settings.train.seed)
    model = FramewiseTCN(3 * train[0].image.shape[0], num_classes, hidden, layers)
    cfg = replace(settings.train, lr=1e-3, warmup_steps=0)
    fit = fit_framewise(model, train, cfg)
    preds = {v.name: predict_framewise(model, v) for v in test}
    metrics = score(ground_truth(test), preds, settings.theta)
    return RunResult(label, metrics, preds, fit, time.perf_counter() - t0, cfg.epochs)


def run_rows(specs: Sequence[SegmentationRow], train_videos: Sequence[Video], test_videos: Sequence[Video],
             samples: dict[str, Sample], settings: Settings, *, desc: str = "Chapter 6",
             keep_models: bool = False) -> dict[tuple, RunResult]:
    """Every distinct representation of ``specs`` trained once; results by representation key."""
    from ..progress import steps, terminal

    groups = unique_representations(specs)
    results: dict[tuple, RunResult] = {}
    for key in steps(list(groups), desc, label=lambda k: groups[k][0].label):
        spec = max(groups[key], key=lambda s: (s.table, s.row) in HEADLINE)
        st = settings.for_spec(spec)
        kw = dict(height=st.height, frames_per_px=st.frames_per_px)
        train = render_videos(train_videos, samples, spec.representation(), **kw)
        test = render_videos(test_videos, samples, spec.representation(), **kw)
        res = run_detr(train, test, st, label=spec.label, keep_model=keep_models)
        results[key] = res
        terminal(f"  {spec.label}: mAP_action {percent(res.value('mAP_action')):.1f} "
                 f"mAP_video {percent(res.value('mAP_video')):.1f} ({res.seconds:.0f} s, {st.train.epochs} epochs)")
    return results


# --------------------------------------------------------------------------- the model probe

PROBE_HEADER = ("variant", "two-stage", "DN groups", "epochs", "fit videos", "validation videos", "mAP_video",
                "mAP_action (classes present)", "F1", "seconds")


def variant_probe(train_videos: Sequence[Video], samples: dict[str, Sample], settings: Settings,
                  variants: Sequence[dict], *, val_fraction: float, seed: int, epochs: int,
                  spec: SegmentationRow | None = None) -> list[list]:
    """Each model variant (``name`` plus :class:`~thesis_lib.models.detr.DetrConfig` fields) trained
    for ``epochs`` on the fit part of a validation split carved from the *training* videos by
    recording, and scored once on the held-out recordings: how the profile's model was chosen
    (never on the test view). ``spec``: the representation (default: Table 6.3's pva)."""
    from ..data.pku_mmd_videos import validation_split
    from ..progress import steps

    spec = spec or next(r for r in TABLE_ROWS["6.3"] if r.row == "pva")
    fit_v, val_v = validation_split(train_videos, val_fraction, seed)
    kw = dict(height=settings.height, frames_per_px=settings.frames_per_px)
    fit, val = (render_videos(v, samples, spec.representation(), **kw) for v in (fit_v, val_v))
    rows = []
    for variant in steps(list(variants), "DETR variants (validation)", label=lambda v: v["name"]):
        fields = {k: v for k, v in variant.items() if k != "name"}
        model = {**settings.model, **fields}
        st = replace(settings, model=model, train=replace(settings.train, epochs=int(epochs)))
        m = run_detr(fit, val, st, label=variant["name"])
        rows.append([variant["name"], bool(model.get("two_stage", False)), int(model.get("dn_groups", 0)), int(epochs),
                     len(fit), len(val), round(percent(m.value("mAP_video")), 1),
                     round(percent(m.value("mAP_action_present")), 1), round(percent(m.value("F1")), 1),
                     round(m.seconds)])
    return rows


# --------------------------------------------------------------------------- cells and tables

def cells(specs: Sequence[SegmentationRow], results: dict[tuple, RunResult], protocol_title: str,
          source: str = "real") -> list[Cell]:
    """``result`` cells (%) of every spec, plus Table 6.6's repeated rows."""
    out = []
    for spec in specs:
        res = results.get(spec.key)
        if res is None:
            continue
        note = (f"{protocol_title}; {spec.label}; official mAP_action (sum of class APs / 52); "
                f"mean over classes present {percent(res.value('mAP_action_present')):.1f}")
        out += [Cell(spec.table, spec.row, col, percent(res.value(m)), "result", "%", source, seeds=1, note=note)
                for col, m in spec.columns().items()]
    by_row = {(s.table, s.row): results.get(s.key) for s in specs}
    for row, (table, src_row) in SUMMARY_6_6.items():
        res = by_row.get((table, src_row))
        if res is not None:
            out.append(Cell("6.6", row, COLUMN_6_6, percent(res.value("mAP_video")), "result", "%", source, seeds=1,
                            note=f"{protocol_title}; repeats Table {table} {src_row} mAP_video"))
    return out


RUN_HEADER = ("table", "row", "representation", "mAP_action (official, /52)", "mAP_action (classes present)",
              "mAP_video", "F1", "2D-AP", "epochs", "seconds")


def run_rows_table(specs: Sequence[SegmentationRow], results: dict[tuple, RunResult],
                   extra: Sequence[RunResult] = ()) -> list[list]:
    """The per-row run table (%), one line per spec, plus extra runs (the frame-wise baseline)."""
    def line(table, row, res):
        m = res.metrics
        return [table, row, res.label, round(percent(m["mAP_action"]), 1), round(percent(m["mAP_action_present"]), 1),
                round(percent(m["mAP_video"]), 1), round(percent(m["F1"]), 1), round(percent(m["2D-AP"]), 1),
                res.epochs, round(res.seconds)]
    rows = [line(s.table, s.row + (f" [{s.prefix.strip()}]" if s.prefix and s.table == "6.2" else ""), results[s.key])
            for s in specs if s.key in results]
    return rows + [line("-", r.label, r) for r in extra]


def vs_thesis(specs: Sequence[SegmentationRow], results: dict[tuple, RunResult], thesis_tables) -> list[list]:
    """``[table, row, column, thesis, regenerated]`` for every written cell."""
    out = []
    for s in specs:
        res = results.get(s.key)
        if res is None:
            continue
        for col, m in s.columns().items():
            out.append([s.table, s.row, col, thesis_tables[s.table].cell(s.row, col), round(percent(res.value(m)), 1)])
    return out


def timelines(videos: Sequence[VideoImage], predictions: dict[str, PKULabels], class_names: Sequence[str], *,
              title: str = "", min_score: float | None = None, rate_hz: float = 30.0):
    """Figs. 6.5/6.6 analogue: per video, predicted segments (top) over the ground truth (bottom);
    colour = class, time in seconds. Predictions shown: those with score >= ``min_score``, or with
    ``None`` the video's n most confident ones, n = its number of ground-truth instances."""
    import matplotlib.pyplot as plt

    cmap = plt.get_cmap("tab20")
    fig, axes = plt.subplots(len(videos), 1, figsize=(12, 1.3 * len(videos) + 0.6), squeeze=False)
    used = set()
    for ax, v in zip(axes[:, 0], videos):
        p = predictions[v.name]
        if min_score is None:
            keep = np.zeros(len(p.confidence), dtype=bool)
            keep[np.argsort(-p.confidence, kind="stable")[:len(v.labels)]] = True
        else:
            keep = p.confidence >= min_score
        for y, (lab, s, e) in ((1, (p.label[keep], p.start[keep], p.end[keep])), (0, (v.labels, v.start, v.end))):
            for c, a, b in zip(lab, s, e):
                ax.broken_barh([(a / rate_hz, (b - a) / rate_hz)], (y + 0.1, 0.8), color=cmap(int(c) % 20),
                               edgecolor="k", linewidth=0.3)
                used.add(int(c))
        ax.set_yticks([0.5, 1.5], ["truth", "pred."])
        ax.set_xlim(0, v.n_frames / rate_hz)
        ax.set_ylim(0, 2)
        ax.set_title(v.name, fontsize=8, loc="left")
    axes[-1, 0].set_xlabel("time [s]")
    handles = [plt.Rectangle((0, 0), 1, 1, color=cmap(c % 20)) for c in sorted(used)]
    fig.legend(handles, [str(class_names[c])[:16] for c in sorted(used)], loc="upper right", fontsize=6,
               ncol=min(6, max(1, len(used))))
    fig.suptitle(title, fontsize=9, x=0.01, ha="left")
    fig.tight_layout(rect=(0, 0, 1, 0.93))
    return fig


__all__ = ["METRICS", "SegmentationRow", "TABLE_ROWS", "SUMMARY_6_6", "COLUMN_6_6", "HEADLINE", "FRAMEWISE_ROW",
           "ROW_SETS", "rows_of", "unique_representations", "render_video", "render_videos", "Settings", "RunResult", "score",
           "run_detr", "run_framewise", "run_rows", "PROBE_HEADER", "variant_probe", "cells", "RUN_HEADER", "run_rows_table", "vs_thesis", "timelines"]
