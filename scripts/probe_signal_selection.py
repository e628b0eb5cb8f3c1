"""Chapter 3 diagnostic: what choosing the checkpoint on the test subjects would add to Table 3.4.

The thesis trains "for a minimum of 150 epochs" with "an early stopping policy based on the accuracy"
and "model checkpoints ... for an increased validation accuracy" (§3.3.7), and its UTD-MHAD protocol
uses "half of the subjects ... for training, while the other half is used for validation" (§3.4.2):
the validation set that picks the checkpoint is the test half, so a Table 3.4 cell of the thesis is
the best epoch on the test subjects. Notebook 02 never does that (final epoch, one test after
training). This script trains rows of one notebook-02 part exactly as the part does (its parameters,
``signal_images.run_table``), tests a copy of the model on the test subjects after every epoch as
well (batch-norm statistics recomputed as for the final test, and once more with the running
statistics the thesis's checkpoint would hold; the random state saved and restored, so that the
training is the cell's own), and prints per run the final-epoch accuracy, the best over epochs, its
epoch and the curve, one JSON line each. It also tests the final network recalibrated with
stochastic depth and dropout switched off (``final_recalibrated_without_drop``): the library's
recalibration runs the network in training mode, where both draw. The best-over-epochs number is
the thesis's protocol, reported as a diagnostic of the gap and never as a table cell.

    python scripts/probe_signal_selection.py --part sparse-skeleton --seeds 0 1 2
    python scripts/probe_signal_selection.py --part dense-inertial --rows "Ours (Dense, Inertial)" --seeds 0 1 2

Measured at 439a029 on the 2-core machine that wrote notebook 02's committed cells (one thread, the
two commands above side by side, ~29 min per seed with the per-epoch tests), the two rows of Table
3.4 that stay more than 2 pp below the thesis. Every final-epoch value repeats the committed cell to
the digit, so the training is the cell's own. Test split, % (seeds 0 / 1 / 2, mean):
- Sparse skeleton (thesis 91.1): final epoch 89.1 / 86.0 / 85.3, 86.8; best epoch with the
  recalibrated statistics 89.3 / 86.5 / 85.3, 87.1 (epochs 35 / 32 / 40); best epoch with the running
  statistics, the thesis's checkpoint, 91.2 / 87.9 / 86.5, 88.5 (+1.7; epochs 31 / 36 / 33); the final
  epoch with the running statistics 90.5 / 87.2 / 85.6, 87.8 (+0.9, ahead in all three seeds); the
  final network recalibrated without stochastic depth and dropout 88.8 / 86.0 / 85.3, 86.8 (no change).
- Dense inertial (thesis 84.9): final epoch 81.4 / 80.5 / 82.3, 81.4; best epoch recalibrated 83.0 /
  81.2 / 83.0, 82.4 (+1.0; epochs 32 / 26 / 34); best epoch with the running statistics 80.9 / 82.3 /
  82.3, 81.9 (+0.5); final with the running statistics 80.2 / 81.9 / 81.6, 81.2 (-0.2); recalibrated
  without stochastic depth and dropout 81.6 / 80.5 / 82.3, 81.5 (+0.1).
The thesis's checkpoint selection on the test subjects is one measured part of both gaps, not all of
it: +1.7 of sparse skeleton's 4.3 pp and +0.5-1.0 of dense inertial's 3.5, with this recipe's 40
evaluations of a one-cycle run whose last epochs barely move. The thesis picked the best of at least
150 evaluations of a step schedule, a larger choice that this CPU recipe cannot repeat, so its share
may be larger there. The sparse skeleton row also scores 0.9 pp more on the test split without the
batch-norm recalibration, which only held-out training subjects may decide: there the same trainings
score 2.1 +- 1.4 SE less without it (``scripts/probe_signal_recipe.py --running-bn-too``, its
docstring), so the recalibration stays.
"""
import argparse
import copy
import json
import tempfile
import time
from pathlib import Path

import lightning as L
import numpy as np
import torch
from torchvision.ops import StochasticDepth

from thesis_lib.data import registry
from thesis_lib.experiments import signal_images as si
from thesis_lib.params import load_parts

from _diagnostics import loader_accuracy, preserved_random_state

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("--part", default="sparse-skeleton", help="the notebook 02 part whose parameters train")
ap.add_argument("--rows", nargs="+", default=None, help="Table 3.4 rows (default: the part's)")
ap.add_argument("--seeds", type=int, nargs="+", default=None, help="training seeds (default: the part's)")
ap.add_argument("--epochs", type=int, default=None, help="epochs instead of the part's (the schedule scales)")
ap.add_argument("--threads", type=int, default=1, help="torch CPU threads (default 1)")
args = ap.parse_args()
torch.set_num_threads(args.threads)


class EveryEpochTest(L.Callback):
    """Test-split accuracy after every training epoch, on a copy of the network (diagnostic only)."""

    def __init__(self, recalibrate_bn: bool):
        self.recalibrate_bn = recalibrate_bn
        self.recalibrated: list[float] = []
        self.running: list[float] = []
        self.without_drop: float | None = None

    def on_train_epoch_end(self, trainer, pl_module):
        from torch.optim.swa_utils import update_bn

        dm = trainer.datamodule
        with preserved_random_state():
            net = copy.deepcopy(pl_module.net)
            if self.recalibrate_bn:
                # as fit_and_test's final test, first, from the epoch's random state: the recalibration runs
                # in training mode, where EfficientNet's drop-connect draws, so its statistics follow that state
                update_bn(dm.train_eval_dataloader(), net, device=pl_module.device)
            self.recalibrated.append(loader_accuracy(net, dm.test_dataloader()))
            # a checkpoint's statistics (without recalibration, the network just tested)
            self.running.append(loader_accuracy(copy.deepcopy(pl_module.net), dm.test_dataloader())
                                if self.recalibrate_bn else self.recalibrated[-1])
            if self.recalibrate_bn and trainer.current_epoch == trainer.max_epochs - 1:
                # the final network recalibrated with stochastic depth and dropout off, so that batch norm
                # sees the inputs it meets in evaluation (in training mode the dropped rows and the
                # survivors' 1 / (1 - p) shift the statistics)
                net = copy.deepcopy(pl_module.net)
                for m in net.modules():
                    if isinstance(m, (StochasticDepth, torch.nn.Dropout)):
                        m.p = 0.0
                update_bn(dm.train_eval_dataloader(), net, device=pl_module.device)
                self.without_drop = loader_accuracy(net, dm.test_dataloader())


p = load_parts("02_cnn_action_recognition", "default")[args.part]
common = dict(optimizer=p["optimizer"], lr=p["lr"], lr_step_epochs=p["lr_step_epochs"], batch_size=p["batch_size"],
              accelerator=p["accelerator"], devices=p["devices"], strategy=p["strategy"], num_nodes=p["num_nodes"],
              num_workers=p["num_workers"], weights_path=p["weights_path"], seed=p["seed"],
              recalibrate_bn=p["recalibrate_bn"], schedule=p["schedule"], weight_decay=p["weight_decay"],
              arch=p["arch"], early_stopping_patience=None)
cfg = si.train_config(epochs=args.epochs or p["epochs"], selection=p["selection"], **common)  # notebook 02's cell, recipes: []
utd = si.prepare(registry.open_dataset("utd_mhad", None, require_real=True, seed=p["seed"]), "cross_subject",
                 per_class=p["utd_per_class"])
rows = args.rows or p["rows"]
seeds = args.seeds or p["seeds"]
probes: list[EveryEpochTest] = []
library_fit = si.fit_and_test


def fit_with_probe(dm, config, **kw):
    probes.append(EveryEpochTest(config.recalibrate_bn))
    return library_fit(dm, config, **kw, callbacks=[probes[-1]])


si.fit_and_test = fit_with_probe  # run_row calls it through the module's name
with tempfile.TemporaryDirectory() as log_dir:
    for spec in si.select_rows("3.4", rows):
        for seed in seeds:  # one seed at a time, so that each line prints as its run ends
            t0 = time.perf_counter()
            probes.clear()
            run = si.run_table(utd, [spec], cfg, seeds=[seed], image_size=p["image_size"], log_dir=Path(log_dir),
                               cache_root=Path(log_dir) / "cache", val_fraction=p["val_fraction"], ais=p["ais"],
                               fused_scaling=p["fused_scaling"])[spec.row].runs[0]
            probe = probes[0]
            final = round(100 * run.metrics["accuracy"], 2)
            rec, runn = (np.round(c, 2).tolist() for c in (probe.recalibrated, probe.running))
            print(json.dumps({"part": args.part, "row": spec.row, "seed": seed, "epochs": cfg.max_epochs,
                              "final_epoch": final, "curve_final": rec[-1],
                              "best_over_epochs": max(rec), "best_epoch": int(np.argmax(rec)) + 1,
                              "gain": round(max(rec) - final, 2),
                              "best_running_bn": max(runn), "best_running_bn_epoch": int(np.argmax(runn)) + 1,
                              "final_recalibrated_without_drop":
                                  None if probe.without_drop is None else round(probe.without_drop, 2),
                              "curve": rec, "curve_running_bn": runn,
                              "seconds": round(time.perf_counter() - t0)}), flush=True)
