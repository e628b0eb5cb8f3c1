"""Chapter 5 probe: a ResNet-18 trunk pretrained on real PKU-MMD skeleton images, in place of ImageNet.

The thesis fine-tunes an ImageNet ResNet-18; no such weights exist here, and notebook 04's random
ResNet-18 embeds small auxiliary sets' evaluation images worse than their own pixels do (README,
Chapter 5). This script pretrains the trunk on another real skeleton dataset instead: the labelled
action instances of the 212 PKU-MMD videos here (Kinect v2, person 1, mapped to UTD-MHAD's 20
Kinect v1 joints), as dense skeleton images rendered exactly as notebook 04 renders UTD-MHAD's,
with the SL-DML recipe (triplet margin + cross-entropy, the notebook's chosen optimiser and size).

PKU-MMD actions that are also UTD-MHAD actions are left out (``UTD_OVERLAP``), so that no
evaluation class of Tables 5.3-5.5 is seen in pretraining under another name; the choice of which
count as the same action is a judgement, listed below. The last ``--held-out`` kept PKU classes are
held out of the pretraining as a one-shot sanity check of it. The trunk's state dict is written as a
whole torchvision ``resnet18`` (with an unused zero ``fc``), which ``weights_path`` loads strictly:

    python scripts/probe_skeleton_pretraining.py --out /tmp/pku_resnet18_32px.pt
    python scripts/probe_one_shot_recipe.py --recipe "{name: R18 PKU 32px 1 ep, trunk: resnet18,
        weights_path: /tmp/pku_resnet18_32px.pt, image_size: 32, epochs: 1}" --val-classes 20 --draws 0 1 2 3 4 5

A probe: pretraining on another action dataset is a stronger prior than ImageNet and not the
thesis's protocol, so its numbers say what such a trunk would change, not what the thesis measured.

Measured at 3b8a46f (one thread, beside the CI job): 1,277 instances of 27 PKU-MMD classes (34 s to
read and render), 20 epochs on the 1,263 of the first 22 in 301 s, 55.6 % one-shot on the last 5
(chance 20; only 14 instances, a check that it learnt, not a measurement). Then
``probe_one_shot_recipe.py`` with these weights on UTD-MHAD's actions 1-23, N held out, draws 0-5,
against the random ResNet-18 (its docstring; trained: notebook 04's search and epochs tables) and the
images' own pixels:

| N held out (train) | pixels | random, untrained | PKU, untrained | random, trained | PKU, trained |
|---|---|---|---|---|---|
| 20 (3) | 55.0 | 37.4 | 44.7 | 40.0 (1 ep) | 39.7 (1 ep) |
| 16 (7) | 60.0 | 42.3 | 46.4 | 48.6 (1 ep) | 49.5 (1 ep) |
| 12 (11) | 63.2 | 43.6 | 51.8 | 58.1 (10 ep) | 54.4 (10 ep) |
| 8 (15) | 67.0 | 46.3 | 60.8 | 70.4 (10 ep) | 70.0 (10 ep) |

Pretraining on another real skeleton dataset keeps 4-15 pp more of what the pixels hold than random
weights do, yet stays 6-14 pp below the pixels untrained, and training on UTD-MHAD's auxiliary classes
then ends where the random trunk ends (within 1 pp, or 3.7 below at 11 classes). Only with 3
training classes would the untrained pretrained trunk beat the chosen recipe (44.7 against 40.0),
still 10 pp under the pixels and 15 under the thesis's 59.4 for that row: not a way to the thesis's
numbers, so notebook 04 does not use it.
"""

from __future__ import annotations

import argparse
import io
import sys
import time
from pathlib import Path

import numpy as np
import torch

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from thesis_lib.config import dataset_dir  # noqa: E402
from thesis_lib.data import pku_mmd  # noqa: E402
from thesis_lib.data.one_shot import OneShotSplit  # noqa: E402
from thesis_lib.data.sample import SKELETON_AXES, Sample  # noqa: E402
from thesis_lib.experiments import one_shot as dml  # noqa: E402
from thesis_lib.outputs import atomic_write_bytes  # noqa: E402
from thesis_lib.progress import steps  # noqa: E402
from thesis_lib.representations import render  # noqa: E402
from thesis_lib.training.metric_learning import MetricLearningConfig, build_embedder, fit_and_evaluate  # noqa: E402

#: PKU-MMD action ids (1-based) that are UTD-MHAD actions under another name, left out of pretraining:
#: clapping (clap), cross hands in front (arm cross), hand waving (wave), pickup (pickup & throw),
#: punching/slapping other person (boxing), pushing other person (push), sitting down (stand to sit),
#: standing up (sit to stand), throw (throw).
UTD_OVERLAP = (6, 7, 13, 22, 26, 27, 33, 34, 41)
#: Kinect v2 (NTU order) joints in UTD-MHAD's Kinect v1 order: head, spine_shoulder (shoulder_center),
#: spine_mid (spine), spine_base (hip_center), then the 16 limb joints, which share the two orders.
V1_FROM_NTU25 = (3, 20, 1, 0) + tuple(range(4, 20))
MIN_FRAMES = 8


def instances(root: Path, size: int):
    """(images, labels 1-based) of every labelled instance outside UTD_OVERLAP, person 1 only."""
    folder = root / "PKU_Skeleton_Renew"
    paths = sorted(p for p in folder.iterdir() if p.name.endswith((".txt", ".txt.xz")))
    images, labels = [], []
    for path in steps(paths, "PKU-MMD videos", label=lambda p: p.name):
        stem = path.name.split(".", 1)[0]
        skeleton = pku_mmd.read_skeleton(path)
        marks = pku_mmd.read_labels(root / "Train_Label_PKU_final" / f"{stem}.txt")
        for k, (label, start, end) in enumerate(zip(marks.label, marks.start, marks.end)):
            if int(label) + 1 in UTD_OVERLAP:
                continue
            frames = skeleton.data[0, int(start):int(end) + 1][:, V1_FROM_NTU25]
            present = skeleton.extra["person_present"][0, int(start):int(end) + 1]
            if len(frames) < MIN_FRAMES or present.mean() < 0.5:
                continue
            sample = Sample(data=frames[None], axes=SKELETON_AXES, modality="skeleton", layout="kinect_v1_20",
                            rate_hz=pku_mmd.RATE_HZ, label=int(label), source=f"{path}#{k}")
            images.append(render("dense", sample, **dml.render_params("dense", size)))
            labels.append(int(label) + 1)
    return images, np.asarray(labels)


def held_out_split(labels: np.ndarray, n_held_out: int) -> OneShotSplit:
    """Every kept class trains but the last ``n_held_out``; each of those has its first instance as reference."""
    classes = sorted(set(labels.tolist()))
    evaluation, auxiliary = classes[len(classes) - n_held_out:], classes[:len(classes) - n_held_out]
    references = np.asarray([int(np.flatnonzero(labels == c)[0]) for c in evaluation])
    queries = np.setdiff1d(np.flatnonzero(np.isin(labels, evaluation)), references)
    split = OneShotSplit(name=f"PKU-MMD {len(auxiliary)} train / {n_held_out} held out",
                         auxiliary=np.flatnonzero(np.isin(labels, auxiliary)), queries=queries,
                         references=references, auxiliary_classes=tuple(auxiliary),
                         evaluation_classes=tuple(evaluation), auxiliary_modality="skeleton",
                         evaluation_modality="skeleton")
    split.check(labels)
    return split


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, required=True, help="where to write the pretrained resnet18 state dict")
    ap.add_argument("--size", type=int, default=32, help="image size (px; notebook 04's skeleton runs: 32)")
    ap.add_argument("--epochs", type=int, default=20, help="pretraining epochs (default 20)")
    ap.add_argument("--held-out", type=int, default=5, help="kept PKU classes held out as a check (default 5)")
    ap.add_argument("--threads", type=int, default=1, help="torch CPU threads (default 1)")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    torch.set_num_threads(args.threads)
    root = dataset_dir("pku_mmd", None)
    t0 = time.perf_counter()
    images, labels = instances(root, args.size)
    kept = sorted(set(labels.tolist()))
    print(f"{len(images)} instances of {len(kept)} PKU-MMD classes (left out: {UTD_OVERLAP}), "
          f"rendered in {time.perf_counter() - t0:.0f} s")
    y = np.searchsorted(kept, labels)  # zero-based over the kept classes, in PKU-MMD's id order
    split = held_out_split(y, args.held_out)
    config = MetricLearningConfig(trunk="resnet18", **dml.RECIPES["sl_dml"], optimizer="adamw", lr=1e-3,
                                  schedule="one_cycle", max_epochs=args.epochs, batch_size=32, m_per_class=4,
                                  image_size=args.size, recalibrate_bn=True, num_workers=0, accelerator="cpu",
                                  devices=1, seed=args.seed)
    model = build_embedder(config, len(split.auxiliary_classes))
    run = fit_and_evaluate(images, y, split, config, model=model)
    print(f"pretrained {args.epochs} epochs on {len(split.auxiliary)} instances in {run.fit_seconds:.0f} s; "
          f"one-shot accuracy on the {args.held_out} held-out PKU classes {100 * run.accuracy:.1f} % "
          f"(chance {100 / args.held_out:.1f})")
    state = {k: v.detach().clone() for k, v in model.trunk.state_dict().items()}
    state["fc.weight"], state["fc.bias"] = torch.zeros(1000, 512), torch.zeros(1000)  # unused: stripped on load
    buffer = io.BytesIO()
    torch.save(state, buffer)
    atomic_write_bytes(args.out, buffer.getvalue())  # a killed run leaves no half-written weights
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
