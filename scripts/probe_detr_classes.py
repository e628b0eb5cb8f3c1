"""Chapter 6: where a committed checkpoint's mAP_action goes, class by class, on the cross-view test view.

The available PKU-MMD subset holds the release's smaller files: most test instances belong to a
few frequent classes, and the other classes present have 1-4 instances each. The official scorer
averages AP over classes (mAP_action), and its AP scores a class with a single true positive 0
(``evaluate segmentation --help``). This script scores a checkpoint written by notebook 05 with the
official AP and with the textbook variant, and splits the mean AP over the classes present into
the frequent classes (at least ``--min-instances`` test instances) and the rare ones. It reads the
test view only, to explain a committed number, never to choose anything.

    python scripts/probe_detr_classes.py results/default/checkpoints/05_detr_segmentation_headline-2pa-both.pt

Measured at d2ea7c8 (the fp16 checkpoints; one thread, ~1 min each), mean AP % official / textbook:
- 6.4 2×pa both: mAP_video 79.6 / 81.5; the 8 frequent (two-person) classes 83.2 / 83.4, the 16
  rare ones 4.5 / 34.6; mAP_action over the classes present 30.8 / 50.9.
- 6.3 pva: mAP_video 57.0 / 60.9; frequent 56.2 / 56.9, rare 9.4 / 59.4; present 25.0 / 58.5.
So on the classes with enough test instances to score, 2×pa both sits above the thesis's
full-dataset mAP_action (77.9); the low official mAP_action is the subset's rare classes.
"""
import argparse
import json

import numpy as np
import torch

from thesis_lib.config import results_dir
from thesis_lib.data import pku_mmd_videos as pv
from thesis_lib.data.pku_mmd import action_names
from thesis_lib.experiments import segmentation as seg
from thesis_lib.metrics.segmentation import evaluate
from thesis_lib.training.detection import ground_truth, load_checkpoint, predict_detr

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("checkpoint", help="a checkpoint written by notebook 05 (results/default/checkpoints/...)")
ap.add_argument("--min-instances", type=int, default=50, help="test instances that make a class frequent (default 50)")
ap.add_argument("--threads", type=int, default=1, help="torch CPU threads (default 1)")
args = ap.parse_args()
torch.set_num_threads(args.threads)

model, ckpt = load_checkpoint(args.checkpoint)
prot = pv.subset_protocol("cross_view")
samples = pv.load_skeletons(prot.test, results_dir("default") / "cache" / "pku_mmd_skeletons")
videos = seg.render_videos(prot.test, samples, ckpt["representation"], height=ckpt["height"],
                           frames_per_px=ckpt["frames_per_px"])
preds = {v.name: predict_detr(model, v, ckpt["window"], nms_iou=ckpt["nms_iou"]) for v in videos}
labels, counts = np.unique(np.concatenate([v.labels for v in videos]), return_counts=True)
frequent = [int(c) for c, n in zip(labels, counts) if n >= args.min_instances]
rare = [int(c) for c, n in zip(labels, counts) if n < args.min_instances]
names = action_names()
for variant in ("official", "textbook"):
    m = evaluate(ground_truth(videos), preds, 0.5, ap=variant)
    per = m["AP_per_class"]  # one-based label -> AP
    mean = lambda cs: round(100 * float(np.mean([per[str(c + 1)] for c in cs])), 1) if cs else None  # noqa: E731
    print(json.dumps({"checkpoint": ckpt.get("extra", {}).get("row", args.checkpoint), "ap": variant,
                      "mAP_video": round(100 * m["mAP_video"], 1),
                      "mAP_action_present": round(100 * m["mAP_action_present"], 1),
                      "frequent": {"classes": [names[c] for c in frequent], "mean_AP": mean(frequent)},
                      "rare": {"classes": len(rare), "mean_AP": mean(rare)}}, ensure_ascii=False))
