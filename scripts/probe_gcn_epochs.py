"""Chapter 4 schedule probe on held-out *training* subjects (the test subjects stay unseen).

The default profile trains the AGCN for 30 epochs (three cosine cycles, restarts every 10) where the
thesis trains 60 (restarts every 20), for the CPU budget. This script measures what the shorter
schedule costs: one Table 4.1 row, trained on the training subjects less the held-out ones and
scored on those (``fusion_gcn.probe_preprocessing`` with the default's preprocessing, final epoch),
for one schedule per invocation, so that two schedules can run side by side on one thread each.
It prints one JSON line (each fold's accuracy, the mean, seconds).

    python scripts/probe_gcn_epochs.py --epochs 30 --folds 1
    python scripts/probe_gcn_epochs.py --epochs 60 --folds 1

Validation only: a schedule it points to still has to be put to notebook 03's parameters and
regenerated there. ``--precision`` defaults to the parameters' bf16-mixed; on a CPU without native
bf16 (``benchmark gcn`` prints ``cpu.native_bf16``) give ``32-true``: on an AVX2-only AMD EPYC a
60-epoch fold in bf16 was in about its 3rd epoch after 55 min (0.55 sequences/s against fp32's 6.2) and
was stopped.

Measured at e0373ad on that AMD EPYC (2 cores, AVX2 only), ``--folds 1 --precision 32-true
--threads 1``, the two schedules side by side, Skeleton + IMU (Center), T = 64, training subject 1
held out (324 fit / 107 validation samples), final epoch:
- 30 epochs (restarts every 10): 92.5 % (99 of 107), 2,370 s;
- 60 epochs (restarts every 20, the thesis's schedule): 99.1 % (106 of 107), 4,664 s.
One fold, so seven samples: it does not order the schedules by itself (fold-to-fold spread in the
preprocessing probe was up to 25 pp), but it is the measured side of the default's Table 4.1 gap
(Center 91.2 against the thesis's 94.4): the 30-epoch default leaves accuracy on the table, and the
60 epochs it would take double the headline part's hour. Next: folds 3 / 5 / 7 of both schedules.
"""
import argparse
import json
import time

import torch

from thesis_lib.data import registry
from thesis_lib.experiments import fusion_gcn as fg
from thesis_lib.params import load_parts
from thesis_lib.training.graph import PRECISIONS

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("--epochs", type=int, required=True, help="epochs, three cosine cycles (the default: 30; thesis: 60)")
ap.add_argument("--row", default="Skeleton + IMU (Center)", choices=sorted(fg.REGENERABLE_4_1),
                help="Table 4.1 row (default: the fused headline row)")
ap.add_argument("--folds", type=int, default=None,
                help="hold out the first N training subjects in turn (default: every training subject)")
ap.add_argument("--per-class", type=int, default=None, help="cap samples per class and split (a quick check)")
ap.add_argument("--precision", default=None, choices=PRECISIONS,
                help="autocast precision (default: the parameters'; 32-true where the CPU lacks native bf16)")
ap.add_argument("--threads", type=int, default=1, help="torch CPU threads (default 1)")
args = ap.parse_args()
torch.set_num_threads(args.threads)

p = load_parts("03_fusion_gcn", "default")["headline"]  # the default's preprocessing and optimiser
prep = fg.Preprocessing(frames=p["frames"], pad=p["pad"], imu_pad=p["imu_pad"], imu_scale=p["imu_scale"],
                        centre=p["centre"], rotate=p["rotate"])
cfg = fg.train_config(epochs=args.epochs, batch_size=p["batch_size"], lr=p["lr"], weight_decay=p["weight_decay"],
                      precision=args.precision or p["precision"], num_workers=0, accelerator="cpu", devices=1)
data = registry.open_dataset("utd_mhad", None, require_real=True, seed=p["seed"])
utd = fg.prepare(data, "cross_subject", per_class=args.per_class)
t0 = time.perf_counter()
row = fg.probe_preprocessing(utd, {f"{args.epochs} epochs": prep}, cfg, variant=fg.REGENERABLE_4_1[args.row].variant,
                             folds=args.folds, channels=p["channels"])[0]
h = fg.PROBE_HEADER
print(json.dumps({"row": args.row, "epochs": args.epochs, "restart_epochs": cfg.restart_epochs,
                  "val_accuracy": row[h.index("val accuracy")], "std": row[h.index("std")],
                  "per_fold": row[h.index("per fold")], "val_subjects": row[h.index("val subjects")],
                  "frames": prep.frames, "precision": cfg.precision, "seconds": round(time.perf_counter() - t0),
                  "threads": args.threads}), flush=True)
