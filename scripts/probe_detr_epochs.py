"""Chapter 6 epoch-budget probe: one DETR row's validation mAP along its training (never the test view).

Notebook 05 trains its headline rows (Table 6.3 pva, Table 6.4 2×pa both) ``headline_epochs`` and
the ablation rows ``epochs``, final epoch, and scores the test view once. Whether a longer budget
pays is measured here on the split that notebook's model probe uses: the training videos carved
by recording (``val_fraction``, ``seed``), trained on the fit recordings and scored on the
held-out ones after each epoch of ``--score-at``. With warm-up then a constant learning rate and
one seeded crop stream, the weights after epoch e of a longer run are those of an e-epoch run, so
one run gives the whole curve.

    python scripts/probe_detr_epochs.py --table 6.4 --row "2×pa both" --epochs 48 --score-at 6 12 24 36 48
    python scripts/probe_detr_epochs.py --table 6.3 --row pva --epochs 48 --score-at 6 12 24 36 48

Measured at c102dc5 (the default parameters then, headline_epochs 24; one thread each, the two side
by side, ~14 min; 115 fit and 27 validation videos), validation mAP_video % after 6 / 12 / 24 / 36 / 48
epochs:
- 6.4 2×pa both: 20.6 / 38.6 / 47.5 / 58.1 / 53.8 (mean over the classes present 9.4 / 12.5 / 15.3 /
  21.0 / 20.0);
- 6.3 pva: 14.1 / 28.7 / 34.4 / 37.6 / 41.0 (5.5 / 8.5 / 11.0 / 13.0 / 12.7).
Both rows score higher after 48 epochs than after 24, so the default profile's headline rows train 48
(with 27 validation videos, the dip from 36 to 48 on 2×pa both is within the curve's noise).
Longer, measured at 7dfb7e4 (``--table 6.3 --row pva --epochs 96 --score-at 48 60 72 84 96``, beside
two notebook parts): 41.0 / 38.9 / 39.2 / 41.8 / 42.8 after 48 / 60 / 72 / 84 / 96 epochs, a plateau
within the noise of 27 videos, so 48 stays (the 48-epoch value repeats the first run's digit for digit).
"""
import argparse
import json
import time

import torch

from thesis_lib.config import results_dir
from thesis_lib.data import pku_mmd_videos as pv
from thesis_lib.experiments import segmentation as seg
from thesis_lib.models.detr import DETR, DetrConfig, LossWeights
from thesis_lib.params import load_parts
from thesis_lib.training.detection import DetectionTrainConfig, fit_detr, ground_truth, predict_detr

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("--table", default="6.4", help="Table of the row (default 6.4)")
ap.add_argument("--row", default="2×pa both", help="row name (default: 2×pa both)")
ap.add_argument("--epochs", type=int, default=48, help="epochs to train (default 48)")
ap.add_argument("--score-at", type=int, nargs="+", default=None, help="epochs after which to score (default: the last)")
ap.add_argument("--part", default="tables-6-3-6-5", help="the default profile's part whose parameters to use")
ap.add_argument("--threads", type=int, default=1, help="torch CPU threads (default 1)")
args = ap.parse_args()
torch.set_num_threads(args.threads)

p = load_parts("05_detr_segmentation", "default")[args.part]
spec = next((s for s in seg.TABLE_ROWS[args.table] if s.row == args.row), None)
if spec is None:
    raise SystemExit(f"no row {args.row!r} in Table {args.table}: {[s.row for s in seg.TABLE_ROWS[args.table]]}")
prot = pv.subset_protocol(p["protocol"], p["data_root"])
samples = pv.load_skeletons(prot.train, results_dir("default") / "cache" / "pku_mmd_skeletons")
fit_v, val_v = pv.validation_split(prot.train, p["val_fraction"], p["seed"])
kw = dict(height=p["height"], frames_per_px=p["frames_per_px"])
fit, val = (seg.render_videos(v, samples, spec.representation(), **kw) for v in (fit_v, val_v))
model_fields = {k: p[k] for k in ("backbone", "pretrained", "d_model", "nheads", "enc_layers", "dec_layers",
                                  "dim_feedforward", "dropout", "num_queries", "aux_loss", "dn_groups", "two_stage")}
cfg = DetectionTrainConfig(epochs=args.epochs, crops_per_video=p["crops_per_video"], window=p["window"],
                           batch_size=p["batch_size"], lr=p["lr"], lr_backbone=p["lr_backbone"],
                           weight_decay=p["weight_decay"], warmup_steps=p["warmup_steps"], grad_clip=p["grad_clip"],
                           nms_iou=p["nms_iou"], seed=p["seed"], device=p["device"])
weights = LossWeights(ce=p["loss_ce"], l1=p["loss_l1"], giou=p["loss_giou"], eos_coef=p["eos_coef"])
score_at = set(args.score_at or [args.epochs])
torch.manual_seed(cfg.seed)
model = DETR(DetrConfig(**{**model_fields, "num_classes": 51}))
t0 = time.perf_counter()


def on_epoch(epoch: int, row: dict) -> None:
    if epoch + 1 not in score_at:
        return
    preds = {v.name: predict_detr(model, v, cfg.window, nms_iou=cfg.nms_iou) for v in val}
    m = seg.score(ground_truth(val), preds)
    model.train()  # predict_detr leaves the model in eval mode
    print(json.dumps({"row": spec.label, "epoch": epoch + 1, "fit": len(fit), "val": len(val),
                      "val_mAP_video": round(100 * m["mAP_video"], 1),
                      "val_mAP_action_present": round(100 * m["mAP_action_present"], 1),
                      "loss": round(row["loss"], 3), "seconds": round(time.perf_counter() - t0),
                      "threads": args.threads}), flush=True)


fit_detr(model, fit, cfg, weights=weights, on_epoch=on_epoch)
