"""Chapter 5 diagnostic: what the public code's model selection on the evaluation classes adds.

The public SL-DML code (``raphaelmemmesheimer/sl-dml``, ``train.py``) trains with
pytorch-metric-learning's ``TrainWithClassifier`` and an ``end_of_epoch_hook`` that tests after
every epoch on its ``dataset_dict = {"samples": ..., "val": ...}`` and keeps the best models by
that accuracy. In its ``final_train`` mode those two sets are the *test* references and queries,
i.e. the evaluation classes: the best model it keeps is chosen on the evaluation set, and a number
read from it, or from the logged per-epoch accuracies, is the best epoch on the evaluation classes.
Notebook 04 never does that (final epoch, one evaluation after training). This script trains Table 5.3-5.5 cells with
the default's recipe exactly as notebook 04's ``utd``/``transfer`` parts do, evaluates the cell's
evaluation split after every epoch as well (on a copy of the model, batch-norm statistics
recomputed as for the final evaluation, the random state saved and restored, so that training is
the cell's own), and prints per run the final-epoch accuracy, the best over epochs, its epoch and
the whole curve, one JSON line each. The best-over-epochs number is the public code's protocol,
reported as a diagnostic of the gap to the thesis and never as a table cell.

    python scripts/probe_one_shot_selection.py --table 5.3 --columns Skl. --seeds 0 [--epochs 30]

Measured at 9bda6f1 on the 2-core machine that wrote notebook 04's committed cells (one thread,
beside another probe job; seed 0, the default's recipe: ResNet-18 random, 32 px, inertial 64 px,
10 epochs for every cell, before the epochs by auxiliary-set size: ``--epochs 10`` repeats them). Every final-epoch value below that the committed tables hold as a single seed repeats
it to the digit (e.g. Table 5.3 inertial 23/4 53.66, 15/12 48.92; fused 23/4 92.68), so the
training is the cell's own. Final epoch -> best over the 10 epochs (its epoch), thesis:
- Table 5.3, skeleton: 23/4 95.9 -> 96.8 (9), 92.7; 19/8 76.4 -> 80.5 (5), 74.8; 15/12 75.7 -> 81.6
  (7), 81.1; 11/16 61.9 -> 62.8 (7), 77.7; 7/20 46.2 -> 52.0 (2), 57.2; 3/24 30.2 -> 42.5 (1), 59.4.
- inertial: 23/4 53.7 -> 70.7 (1), 81.3; 19/8 45.1 -> 59.8 (1), 74.0; 15/12 48.9 -> 51.9 (4), 63.5;
  11/16 38.9 -> 40.1 (7), 43.3; 7/20 27.4 -> 29.7 (3), 41.3; 3/24 15.2 -> 26.7 (2), 29.2.
- fused: 23/4 92.7 -> 92.7 (8), 90.2; 19/8 70.3 -> 73.6 (7), 76.0; 15/12 63.0 -> 65.1 (6), 78.7;
  11/16 54.0 -> 57.5 (7), 69.4; 7/20 35.8 -> 49.6 (4), 65.0; 3/24 23.8 -> 29.0 (2), 44.7.
- Table 5.4 (inter-joint): 21/6 wrist 52.2 -> 64.7 (6), 80.4; 6/21 leg 15.5 -> 28.1 (1), 28.3;
  6/6 wrist 67.4 -> 67.4 (10), 18.8; 6/6 leg 41.9 -> 54.3 (1), 59.7.
- Table 5.5 (inter-modal): sparse skeleton -> inertial 12.8 -> 13.8 (6), 35.5; sparse inertial ->
  skeleton 26.4 -> 27.8 (6), 40.5; dense skeleton -> inertial 23.4 -> 28.4 (1), 23.1; dense inertial
  -> skeleton 33.5 -> 61.4 (1), 40.5.
Seeds 1 and 2 of the skeleton column (``--columns Skl. --seeds 1 2``), means over the 3 seeds, final
epoch (the committed cells to the digit) -> best: 23/4 92.4 -> 95.9, 19/8 76.6 -> 82.2, 15/12 71.4 ->
75.8, 11/16 57.9 -> 61.9, 7/20 47.5 -> 53.2, 3/24 29.7 -> 44.6 (+6.3 on average; the best epoch is
the first in all three seeds at 3/24 and the first or second at 7/20).
Choosing the epoch on the evaluation classes adds 6.0 pp on average over Table 5.3's 18 cells
(0 to 17), most where few auxiliary classes or the IMU's other placement leave a curve that peaks in
the first epochs and then falls (3/24, inertial 23/4 and 19/8, fused 7/20: +11 to +17). It brings
the 18 cells' mean distance to the thesis from 14.4 to 9.0 pp (seed 0), and 7 instead of 4 cells
within 5 pp of it: one measured part of the gap, not all of it (3/24 skeleton stays 16.9 pp short).
Validation, not the evaluation classes, decides what the default may use: on held-out auxiliary
classes (``scripts/probe_one_shot_recipe.py``, its docstring) fewer epochs gain 2-7 pp with 3-7
training classes and lose from 11 on.

Measured at f22a627 (one thread, two jobs side by side), the two Table 5.3 cells the epochs rule
lowered, seeds 0 / 1 / 2, ``--rows "11 train" --columns Inertial Fused`` with the part's rule and
with ``--epochs 10``: inertial 11/16 at 1 epoch 31.2 / 34.4 / 26.9 (mean 30.8) against 38.9 / 35.6 /
37.0 (37.2) at 10; fused 11/16 at 3 epochs 46.8 / 44.7 / 54.7 (48.7) against 54.1 / 54.5 / 54.9
(54.5). The committed one-seed drops are not seed noise: at 11 auxiliary classes the held-out-class
ties (inertial 43.6 / 46.0 / 42.8 for 1 / 3 / 10 epochs) do not carry to the evaluation classes. One
visible difference: the validation classes are drawn from actions 1-23, whose IMU sits on the wrist
except for 22-23, while every Table 5.3 evaluation set holds the thigh actions 24-27. The rule is
left as the validation chose it (changing it on this evidence would select on the test split).

Measured at 5e4ca33 (one thread, beside another probe job), the inertial images scaled per sensor
(then ``--per-sensor``, now ``--inertial-scaling per_sensor``: accelerometer and gyroscope each to [0, 1]
before rendering, where the whole-image range is the gyroscope's deg/s), seed 0, the part's epochs rule,
final epoch (best over epochs), against the committed whole-image cells and the thesis:
- Table 5.3 inertial: 23/4 77.2 (92.7) vs 53.7, thesis 81.3; 19/8 75.2 (80.9) vs 45.1, 74.0; 15/12 66.5
  (69.5) vs 48.9, 63.5; 11/16 50.6 vs 31.2, 43.3; 7/20 40.7 vs 25.8, 41.3; 3/24 31.3 vs 22.7, 29.2.
- Table 5.4: 21/6 wrist 75.0 vs 52.2, 80.4; 6/21 leg 24.8 vs 24.0, 28.3; 6/6 wrist 76.1 vs 40.8, 18.8;
  6/6 leg 48.9 vs 44.6, 59.7.
Every Table 5.3 inertial cell rises (+8.6 to +30.1 pp) to within 5 pp of the thesis or above it: the
whole-image scaling, which leaves the accelerometer (g) a flat colour beside the gyroscope, is the measured
cause of that column's gap. The evaluation sets hold the thigh-IMU actions 24-27, where the accelerometer's
orientation to gravity tells sitting down from standing up; the recipe probe's wrist-only validation draws
had seen no difference (``scripts/probe_one_shot_recipe.py``, its docstring). This is a diagnostic on the
test split, not a choice: notebook 04's search chooses the scaling on held-out auxiliary classes that hold
the thigh actions 22-23 (table ``5_inertial_scaling``).
"""
import argparse
import copy
import json
import time

import lightning as L
import numpy as np
import torch

from thesis_lib.data import registry
from thesis_lib.experiments import one_shot as dml
from thesis_lib.params import load_parts
from thesis_lib.training.metric_learning import MetricLearningConfig, build_embedder, evaluate_split, fit_and_evaluate

from _diagnostics import preserved_random_state


ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("--table", default="5.3", choices=["5.3", "5.4", "5.5"], help="the UTD-MHAD table (default 5.3)")
ap.add_argument("--rows", nargs="+", default=None, help="only rows whose label contains one of these strings")
ap.add_argument("--columns", nargs="+", default=None, help="only these columns (e.g. Skl. Inertial Fused)")
ap.add_argument("--seeds", type=int, nargs="+", default=[0], help="training seeds (default 0)")
ap.add_argument("--epochs", type=int, default=None, help="epochs instead of the part's (the schedule scales with them)")
ap.add_argument("--part", default="utd", help="the notebook 04 part whose parameters train (default utd)")
ap.add_argument("--inertial-scaling", choices=dml.INERTIAL_SCALINGS, default=None,
                help="inertial images: whole_image (the thesis) or per_sensor (accelerometer and gyroscope each "
                     "to [0, 1] before rendering); default: the part's parameter. The docstring's measurements that "
                     "name --per-sensor were made with per_sensor, the others with whole_image")
ap.add_argument("--threads", type=int, default=1, help="torch CPU threads (default 1)")
args = ap.parse_args()
torch.set_num_threads(args.threads)


class EveryEpochEvaluation(L.Callback):
    """One-shot accuracy of the evaluation split after every training epoch (diagnostic only)."""

    def __init__(self, images, labels, split, config):
        self.images, self.labels, self.split, self.config = images, labels, split, config
        self.curve: list[float] = []

    def on_train_epoch_end(self, trainer, pl_module):
        from torch.optim.swa_utils import update_bn

        with preserved_random_state():
            model = copy.deepcopy(pl_module.model)
            if self.config.recalibrate_bn:  # as the final evaluation of fit_and_evaluate
                update_bn(trainer.datamodule.train_eval_dataloader(), model, device=pl_module.device)
            res = evaluate_split(model, self.images, self.labels, self.split, batch_size=max(self.config.batch_size, 64),
                                 image_size=self.config.image_size, normalize=self.config.normalize,
                                 normalize_embeddings=self.config.normalize_embeddings)
            self.curve.append(float(res.accuracy))


p = load_parts("04_one_shot_dml", "default")[args.part]
trunk, weights, normalize = dml.trunk_from(p["trunk"], p["weights_path"])
config = MetricLearningConfig(trunk=trunk, weights_path=weights, normalize=normalize, optimizer=p["optimizer"],
                              lr=p["lr"], schedule=p["schedule"], max_epochs=args.epochs or p["epochs"],
                              batch_size=p["batch_size"], m_per_class=p["m_per_class"], selection="last",
                              recalibrate_bn=p["recalibrate_bn"], num_workers=0, accelerator="cpu", devices=1,
                              seed=p["seed"])
# the part's epochs by auxiliary-set size, unless --epochs sets one number for every cell
settings = dml.RunSettings(config, image_size=p["image_size"], keep_embeddings=False, fused_scaling=p["fused_scaling"],
                           inertial_scaling=args.inertial_scaling or p["inertial_scaling"],
                           modality_image_size=p["modality_image_size"],
                           epochs_by_auxiliary={} if args.epochs else p["epochs_by_auxiliary"])
utd = registry.open_dataset("utd_mhad", None, require_real=True, seed=p["seed"])
labels = np.asarray(utd.labels, dtype=np.int64)
bank = dml.ImageBank(utd)
specs = [s for s in dml.specs([args.table]) if dml.regenerable(s, utd)[0]
         and (args.rows is None or any(r in s.row for r in args.rows))
         and (args.columns is None or s.column in args.columns)]
if not specs:
    raise SystemExit(f"no regenerable Table {args.table} cell matches --rows {args.rows} --columns {args.columns}")
for spec in specs:
    split = dml.split_for(spec, utd)
    train_mod, eval_mod = spec.modality, spec.evaluation_modality or spec.modality
    size = settings.image_size_for(train_mod)
    evaluated = np.concatenate([split.queries, split.references])
    scaling = settings.fused_scaling, settings.inertial_scaling
    images = bank.images(train_mod, spec.kind, size, np.concatenate([split.auxiliary, evaluated]), *scaling)
    eval_images = bank.images(eval_mod, spec.kind, size, evaluated, *scaling) if eval_mod != train_mod else None
    for seed in args.seeds:
        cfg = dml.spec_config(spec, settings, seed)
        t0 = time.perf_counter()
        probe = EveryEpochEvaluation(images if eval_images is None else eval_images, labels, split, cfg)
        L.seed_everything(cfg.seed, workers=True, verbose=False)  # as one_shot.fit_spec: the model is built seeded
        model = build_embedder(cfg, len(split.auxiliary_classes))
        run = fit_and_evaluate(images, labels, split, cfg, eval_images=eval_images, model=model,
                               callbacks=[probe])
        curve = [round(100 * a, 2) for a in probe.curve]
        best = int(np.argmax(curve))
        print(json.dumps({"table": spec.table, "row": spec.row, "column": spec.column, "seed": seed,
                          "epochs": cfg.max_epochs, "image_size": cfg.image_size, "final_epoch": round(100 * run.accuracy, 2),
                          "curve_final": curve[-1], "best_over_epochs": curve[best], "best_epoch": best + 1,
                          "gain": round(curve[best] - 100 * run.accuracy, 2), "curve": curve, "inertial_scaling": settings.inertial_scaling,
                          "seconds": round(time.perf_counter() - t0)}), flush=True)
