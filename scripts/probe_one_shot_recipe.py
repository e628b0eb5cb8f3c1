"""Chapter 5 recipe probe on held-out *auxiliary* classes (the evaluation classes stay unseen).

Notebook 04's recipe search (part ``search``) trains on 15 of Table 5.3's auxiliary actions 1-23
and scores one-shot accuracy on the other 8, on skeleton images. This script runs the same
``one_shot.recipe_search`` for other modalities and for fewer training classes (``--val-classes
16``: 7 train, the regime of Table 5.3's small auxiliary sets), with any recipe of the base
parameters or one given inline, and prints one JSON line per recipe (mean over the held-out
draws, each draw's accuracy, seconds).

    python scripts/probe_one_shot_recipe.py --recipe '{name: lite0 lr1e-4, trunk: efficientnet_lite0,
        weights_path: imagenet, image_size: 64, epochs: 20, lr: 0.0001}' --modality inertial --val-classes 16

``--trunk-features`` scores every run twice, on its embedding and on its trunk's pooled features (the
input of the two-layer perceptron), from the same training. Measured at the commit that adds it
(notebook 04's recipe, ResNet-18 random 32 px, inertial images 64 px per sensor; draws 0-5, one thread;
embedding -> trunk features, one-shot accuracy %, and the paired per-draw differences):
- skeleton, 3 train / 20 held out: 1 epoch 40.7 -> 49.3 (+3.9 to +12.0), 3 epochs 37.6 -> 46.4, 10
  epochs 37.5 -> 46.7; 7 train: 1 epoch 49.1 -> 55.6 (+2.2 to +11.7), 3 epochs 43.4 -> 52.6, 10
  epochs 42.4 -> 49.2; 11 train: 3 epochs 54.5 -> 59.3, 10 epochs 58.0 -> 63.3; 15 train (the
  search's regime): 10 epochs 72.2 -> 75.7 (0.0 to +6.1);
- inertial, 3 train, 1 epoch 28.7 -> 38.9; 7 train, 1 epoch 34.4 -> 44.7; 15 train, 10 epochs 58.4
  -> 61.8 (one draw -0.4);
- fused, 3 train, 10 epochs 28.7 -> 37.9; 15 train, 10 epochs 73.2 -> 76.3 (one draw -2.8).
The trunk features lead in every setting, by 3-10 pp in the mean and on 80 of the 84 draws compared
(the other four -2.8 to 0.0), most where few classes train: the perceptron that the metric loss shapes
on the auxiliary classes discards what separates unseen ones, as SimCLR (Chen et al. 2020) found for
its projection head. Notebook 04's ``evaluate_on`` makes this choice. The search's five candidates (15 train / 8 held out, the
same machine, embedding -> trunk features): 3 epochs 69.3 -> 73.3, 10 epochs 72.2 -> 75.7, 20 epochs
73.4 -> 76.4, 64 px 68.6 -> 71.0, Lite0 ImageNet 68.3 -> 74.8; on the trunk features the one-standard-
error rule keeps the 10-epoch recipe (20 epochs lead by 0.7 +- 1.2), as on the embedding, so the
search part need not move to the trunk features for its choice to hold.

``--stage-features`` (with ``--trunk-features``, a ResNet trunk) scores the same runs once more on each
ResNet stage's output (``layer1``-``layer4``), pooled over space (``l1``-``l4``; ``l4`` is the trunk features)
or flattened (``flat1``-``flat3``), alone and concatenated, each stage L2-normalised first. Measured at the
commit that adds it (2-core AMD EPYC, AVX-512, one thread, two jobs side by side; draws 0-5; the chosen
recipe, ResNet-18 random 32 px; trunk features ``l4`` -> third stage ``l3``, mean one-shot accuracy %):

| images | train / held out | epochs | l4 | l3 | l3 - l4 per draw | flat2 | pixels |
|---|---|---|---|---|---|---|---|
| skeleton | 3 / 20 | 1 | 49.3 | 51.6 | | 54.1 | 55.0 |
| skeleton | 7 / 16 | 1 | 55.6 | 56.8 | | 59.3 | 60.0 |
| skeleton | 11 / 12 | 3 | 59.3 | 63.4 | +3.8 / +5.7 / +0.3 / +11.6 / +7.8 / -4.8 | 66.1 | 63.2 |
| skeleton | 11 / 12 | 10 | 63.3 | 69.8 | +1.1 / +1.4 / +10.2 / +7.1 / +7.9 / +11.4 | 71.3 | 63.2 |
| skeleton | 11 / 12 | 20 | 63.7 | 69.3 | -0.5 / +5.1 / +8.0 / +5.7 / +7.3 / +7.8 | 72.6 | 63.2 |
| skeleton | 15 / 8 | 10 | 75.7 | 78.1 | +3.6 / +5.7 / +2.4 / +2.4 / +0.4 / -0.4 | 79.9 | 67.0 |
| fused | 11 / 12 | 10 | 57.7 | 64.3 | -0.3 / +16.7 / -1.6 / +3.0 / +12.2 / +9.5 | 68.0 | |
| inertial, thigh held out | 15 / 8 | 10 | 63.9 | 72.4 | +5.7 / +3.3 / +14.1 / +8.1 / +9.3 / +10.5 | 76.0 | |

The last stage is the one that specialises to the training classes (Yosinski et al. 2014); the third
keeps more of what tells unseen classes apart, ahead in every setting, by 6.5 +- 1.8 SE with 11
skeleton classes at the recipe's 10 epochs. The concatenations add nothing to ``l3`` (``l34`` 63.5 there),
and the flattened stages, which keep the image's layout as the pixels do, lead ``l3`` by a further
1.5 +- 0.9 SE (``flat2``, same runs): within one standard error, so notebook 04 reads the simpler,
size-independent pooled stage (``evaluate_on: trunk.layer3``). With 3-7 classes no stage beats the
images' own pixels. The search's ResNet candidates scored on ``l3`` from the same runs (15 train / 8 held
out, draws 0-5, the search's regime; embedding -> ``l3``): 32 px 3 epochs 69.3 -> 74.3, 10 epochs 72.2 ->
78.1, 20 epochs 73.4 -> 78.2 (paired to 10: +0.1), 64 px 20 epochs 68.6 -> 76.3: on ``l3`` the
one-standard-error rule keeps the 10-epoch recipe the search chose on the embedding, so the search part
need not move to ``l3`` for its choice to hold.

A recipe's ``metric_loss``, ``miner``, ``alpha`` and ``beta`` go to the spec (``OneShotSpec``), where
the library takes them: as recipe fields, ``one_shot.spec_config`` replaced them with SL-DML's own
(triplet loss, multi-similarity miner, 0.5 / 0.5), silently, until the commit that routes them here
(none of the measurements below set them); ``one_shot.Recipe`` now refuses them.

Validation only: the recipe it points to still has to be put to notebook 04's search, whose table
the default's training parts carry (a test checks them against it).

Measured at 4cb8e47 on a 2-core AMD EPYC (one thread each, two side by side; mean over held-out
draws 0 / 1 / 2, one-shot accuracy %):
- inertial images, 15 train / 8 held out (chance 12.5): ResNet-18 random 20 ep at 32 px 53.5 +- 11.1
  (65.6 / 50.8 / 44.0, 475 s), at 64 px 60.7 +- 5.3 (66.8 / 57.7 / 57.7, 563 s): 64 px ahead on every
  draw (+1.2 / +6.9 / +13.7); Lite0 ImageNet 64 px 20 ep 54.6 +- 9.4 (50.6 / 48.0 / 65.3, 516 s). The
  50 Hz IMU has ~3x the skeleton's samples per action, which 32 px columns drop.
- skeleton images, 7 train / 16 held out (chance 6.2, the regime of Table 5.3's small auxiliary
  sets): ResNet-18 random 32 px 20 ep 42.8 +- 0.7 (42.3 / 43.6 / 42.4); Lite0 ImageNet 64 px 20 ep at
  lr 1e-4 (closer to the thesis's near-frozen pretrained trunk) 37.6 +- 2.4 (40.3 / 36.0 / 36.6):
  a gentler fine-tune of ImageNet features does not rescue the small auxiliary sets here.

Measured on main bd78a92's code plus 4cb8e47's inertial image size (which no skeleton run uses), on
the 2-core AMD EPYC without AVX-512 that the README names the second machine, one thread each, two
side by side; held-out draws 0 / 1 / 2. The same machine's rerun of notebook 04's search gave
ResNet-18 random 32 px 20 ep 64.1 +- 1.7 and Lite0 ImageNet 64 px 20 ep 69.8 +- 3.3 (committed, from
the first machine: 70.6 and 63.0), so the baselines below are this machine's:
- skeleton images, 15 train / 8 held out: Chapter 3's chosen recipe, Lite0 ImageNet 64 px 20 ep at
  lr 3e-3 and weight decay 0.05, 66.1 +- 4.7 (62.3 / 64.6 / 71.4, 683 s; the search's rerun repeated
  66.1); ResNet-18 random 32 px 20 ep at lr 3e-3, wd 0.05 68.3 +- 6.0 (72.1 / 61.4 / 71.4, 410 s);
  ResNet-18 random 32 px 40 ep (lr 1e-3) 69.3 +- 6.7 (70.4 / 62.2 / 75.4, 734 s). All five lie within
  64-70 %, a band no wider than one machine's rounding moves a single recipe (6 pp): three draws with
  one training run each cannot order these recipes. Six draws (0-5) of the search's two leaders:
  Lite0 ImageNet 64 px 20 ep 69.9 +- 3.6 (66.0 / 72.0 / 71.4 / 65.3 / 74.6 / 70.2, 1460 s) and ResNet-18
  random 32 px 20 ep 69.3 +- 7.7 (65.2 / 65.0 / 62.1 / 75.0 / 82.3 / 66.1, 830 s): draws 0-2 repeat the
  search's 69.8 and 64.1, and the paired difference is +0.6 +- 3.2 pp (mean +- standard error over
  the six draws), a tie where three draws had shown a 5.7 pp lead.
- skeleton images, 7 train / 16 held out, *no training* (epochs 0: ImageNet Lite0 features through
  the untrained projection head, batch norm recomputed on the auxiliary images): 24.0 +- 4.5 at 64 px,
  25.4 +- 3.0 at 128 px, against 42.8 for the trained ResNet-18 of the first list. At these sizes ImageNet features
  alone separate these images' classes poorly, so they do not explain by themselves how the thesis's
  near-frozen fine-tune (RMSprop lr 1e-6, 224 px, untested here) reaches 59.4 % with 3 auxiliary classes.

Measured at becc05f on the same machine (one thread, beside a probe job), the search's chosen recipe
at the inertial images' size: inertial images, 15 train / 8 held out, ResNet-18 random 10 ep at 64 px
59.5 +- 16.0 (77.7 / 53.3 / 47.6, 257 s; the search's inertial-size table to the digit), at 128 px
58.8 +- 12.0 (69.6 / 45.9 / 60.9, 1294 s; paired -8.1 / -7.4 / +13.3). Unlike Chapter 3's inertial
rows, the one-shot inertial images gain nothing from 128 px, at 5x the time: resolution does not
explain the inertial column's gap to the thesis (4-29 pp in Table 5.3).

Measured at 9bda6f1 on the machine that wrote notebook 04's cells (one thread, beside two probe
jobs), the epochs of the chosen recipe by number of training classes, six held-out draws (0-5),
paired difference to 10 epochs +- its standard error:
- skeleton, 3 train / 20 held out (``--val-classes 20``, chance 5 %): 1 / 2 / 3 / 5 / 10 epochs
  40.0 / 39.5 / 40.0 / 37.2 / 37.7 (1 epoch +2.3 +- 1.4);
- skeleton, 7 train / 16 held out: 48.6 / 45.2 / 47.0 / 44.7 / 41.4 (1 epoch +7.3 +- 2.6, 3 epochs
  +5.7 +- 2.6);
- skeleton, 11 train / 12 held out: 1 / 3 / 10 epochs 53.9 / 54.4 / 58.1 (1 epoch -4.2 +- 2.6);
- inertial at 64 px, 15 train / 8 held out: 1 / 2 / 3 / 10 epochs 47.3 / 49.1 / 57.2 / 63.1 (1 epoch
  -15.8 +- 4.4).
With 7 or fewer training classes the random-init trunk is best after one epoch and loses with more;
from 11 classes on, and for the inertial images, the 10 epochs stay best. A recipe per auxiliary-set
size would thus raise Table 5.3's 7/20 and 3/24 rows by a few points on this evidence (the
evaluation-class curves of ``scripts/probe_one_shot_selection.py`` peak in epochs 1-2 there too),
far from closing their 10-29 pp gaps. Notebook 04's part ``epochs`` now makes this measurement for
every modality (``one_shot.epochs_search``, table ``5_epochs_by_size``; its skeleton rows repeat the
numbers above to the digit), and the training parts train by the rule it chooses.

Measured at f22a627 with ``--per-sensor`` (one thread, beside another job), the sensor scaling that explains much of
Chapter 3's dense inertial gap (``scripts/probe_signal_recipe.py --per-sensor``): inertial images,
15 train / 8 held out, ResNet-18 random 64 px 10 ep, six draws: whole-image 63.1 (77.7 / 53.3 / 47.6
/ 67.3 / 73.4 / 59.3; draws 0-2 the search's inertial-size table to the digit), ``--per-sensor`` 63.0
(71.7 / 56.5 / 54.4 / 57.3 / 76.2 / 61.7), paired -0.1 +- 2.6 SE: the one-shot inertial images gain
nothing from it, so the inertial column's gap has another cause.

That validation held out wrist actions only (actions 1-21; 22-23 fall in a draw by chance), while every
Table 5.3 evaluation set holds the thigh-IMU actions 24-27. Measured at 5e4ca33 with ``--thigh-held-out``
(every draw holds out 22 and 23 beside six drawn wrist actions; 15 wrist actions train), same recipe, six
draws, one thread beside two jobs: whole-image 49.8 (54.7 / 53.3 / 38.1 / 47.8 / 57.1 / 48.2), per-sensor
59.5 (62.8 / 56.5 / 50.6 / 58.3 / 54.3 / 74.5), paired +9.6 +- 4.1 SE, ahead on five of six draws (draws
0-2, notebook 04's modality draws: +7.9 +- 2.7). With the thigh actions among the held-out classes the
scaling matters, as the test-split diagnostic of ``scripts/probe_one_shot_selection.py`` had shown first
(this validation design was chosen after that diagnostic: a weaker separation than a design fixed
beforehand, said in the README and the parameters). Notebook 04's search
now makes this measurement (``one_shot.inertial_scaling_search``, table ``5_inertial_scaling``).

Measured at 4a33613 with ``--modality fused --thigh-held-out [--fused-per-sensor]`` (the chosen recipe,
ResNet-18 random 32 px 10 ep, six draws, two jobs side by side): the fused images' IMU part scaled as one
block, as notebook 04 does (then ``per_modality`` for both parts), 74.3 (71.3 / 65.4 / 72.5 / 75.3 / 81.0 /
80.2), per sensor first 69.5 (65.6 / 61.4 / 66.8 / 66.4 / 82.2 / 74.9): paired -4.7 +- 1.4 SE, behind on
five of six draws. Beside the skeleton, the accelerometer's extra colour costs the fused images; the fused
column's gap (6-29 pp in Table 5.3) has another cause, and the fused images keep their IMU part as it is.

Measured at 8183b90 (fused, beside another probe) and f765aaa (Lite0, beside the CI job), one thread, the cause (``scripts/probe_fused_contrast.py``
holds the rest): the chosen recipe on fused images, plain draws 0-5, 15 train / 8 held out, 72.8 (71.7 /
65.4 / 68.5 / 71.8 / 83.9 / 75.4), beside the skeleton images' 70.4 on the same draws (the search). And the
thesis's optimiser on the ImageNet stand-in, ``--recipe "{name: lite0 thesis optimiser, trunk:
efficientnet_lite0, weights_path: imagenet, image_size: 64, epochs: 10, optimizer: rmsprop, lr: 1.0e-6,
schedule: none}" --val-classes 20 --draws 0 1 2 3 4 5`` (3 train): 23.3 +- 1.9 (24.9 / 25.6 / 21.0 / 21.6 /
24.6 / 22.1), against the random ResNet-18's 40.0 after one epoch (notebook 04's epochs table) and the
images' own pixels' 55.0: a pretrained trunk that barely moves does not keep what the pixels hold.
The random ResNet-18 untrained, ``--recipe "{name: R18 random 32px 0 ep, trunk: resnet18, image_size: 32,
epochs: 0, schedule: none}" --val-classes N`` (batch-norm statistics recomputed, draws 0-5): 37.4 / 42.3 /
43.6 / 46.3 with N = 20 / 16 / 12 / 8 (pixels 55.0 / 60.0 / 63.2 / 67.0; trained, notebook 04's search and
epochs tables, 40.0 / 48.6 / 58.1 / 70.4): the embedder loses 18-21 pp of what the pixels hold before it
trains, and training wins it back only with 15 classes. At ``image_size`` 64 and 128 (N = 20) the untrained
embedder scores 36.9 and 35.8: a larger input does not keep more.

Measured at 2550564 plus ``trunk: resnet18_small_input`` (the 3x3 stride-1 stem without max-pool,
``thesis_lib/models/small_input_resnet.py``), one thread, two jobs side by side, 20 held out, draws 0-5:
untrained (epochs 0, schedule none) 32.8 +- 1.3 (32.6 / 33.2 / 31.1 / 35.1 / 32.2 / 33.0, 82 s), one epoch
28.3 +- 2.9 (28.3 / 30.9 / 26.5 / 23.6 / 29.3 / 31.2, 101 s), against the standard stem's 37.4 and 40.0:
keeping the 32 px image's resolution through the stages loses more of what the pixels hold, not less.

Measured at ffb6233, one thread beside two training jobs, the thesis's input size for the ImageNet
stand-in: ``--recipe "{name: lite0 imagenet 224px 0 ep, trunk: efficientnet_lite0, weights_path: imagenet,
image_size: 224, epochs: 0, schedule: none}" --val-classes 20 --draws 0 1 2 3 4 5`` (3 train, untrained
projection head, batch norm recomputed): 30.0 +- 2.9 (32.5 / 31.6 / 27.8 / 25.8 / 29.3 / 33.3, 950 s),
against the pixels' 55.0 and the untrained random ResNet-18's 37.4 at 32 px: ImageNet features at 224 px
do not hold what the pixels hold either, so the input size is not what the thesis's pretrained trunk had
and ours lacks.
"""
import argparse
import dataclasses
import json
import time

import numpy as np
import torch
import yaml

from thesis_lib.data import one_shot as protocols
from thesis_lib.data import registry
from thesis_lib.experiments import one_shot as dml
from thesis_lib.params import load_parts
from thesis_lib.training.metric_learning import MetricLearningConfig

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("--recipe", action="append", default=[], metavar="NAME|YAML",
                help="a recipe name of params/04_one_shot_dml.yaml's `recipes`, or an inline YAML mapping with "
                     "name, trunk, weights_path, image_size, epochs and any MetricLearningConfig field; repeatable")
ap.add_argument("--modality", default="skeleton", choices=["skeleton", "inertial", "fused"],
                help="images of the probe (default: skeleton, the notebook's search)")
ap.add_argument("--val-classes", type=int, default=None,
                help="auxiliary actions held out per draw, of actions 1-23 (default: the parameters' 8)")
ap.add_argument("--draws", type=int, nargs="+", default=None, help="held-out draws (default: the parameters')")
ap.add_argument("--inertial-scaling", choices=dml.INERTIAL_SCALINGS, default=None,
                help="inertial images: whole_image (the thesis) or per_sensor (accelerometer and gyroscope each "
                     "to [0, 1] before rendering); default: the part's parameter. The docstring's measurements that "
                     "name --per-sensor were made with per_sensor, the others with whole_image")
ap.add_argument("--thigh-held-out", action="store_true",
                help="every draw holds out the auxiliary set's thigh-IMU actions (22, 23) and val-classes - 2 "
                     "wrist actions drawn as usual, so that the held-out classes mix both placements as every "
                     "Table 5.3 evaluation set does (24-27 are thigh actions); the training classes are wrist only")
ap.add_argument("--fused-per-sensor", action="store_true",
                help="fused images: the IMU part scaled per sensor before the fused scaling (an ablation; the "
                     "library's fused images keep the IMU part as one block)")
ap.add_argument("--trunk-features", action="store_true",
                help="also score every run's trunk features (the pooled trunk output, before the two-layer "
                     "perceptron to the embedding) with the same 1-NN: a paired comparison from the same training")
ap.add_argument("--stage-features", action="store_true",
                help="with --trunk-features and a ResNet trunk: also score every run on the pooled output of each "
                     "ResNet stage (layer1-4) and on their concatenations, each stage L2-normalised first")
ap.add_argument("--threads", type=int, default=1, help="torch CPU threads (default 1)")
args = ap.parse_args()
torch.set_num_threads(args.threads)
if args.stage_features and not args.trunk_features:
    raise SystemExit("--stage-features scores the runs that --trunk-features hooks into: give both")
if args.fused_per_sensor:
    if args.modality != "fused":
        raise SystemExit(f"--fused-per-sensor needs --modality fused, not {args.modality}")
    library_sample = dml.modality_sample

    def fused_per_sensor(record, modality, fused_scaling="whole_image", inertial_scaling="whole_image"):
        if modality != "fused":
            return library_sample(record, modality, fused_scaling, inertial_scaling)
        from thesis_lib.representations.fusion import fuse_samples
        from thesis_lib.representations.scaling import scale_parts
        from thesis_lib.representations.sensor_scaling import per_sensor

        parts = [per_sensor(record["inertial"]), record["skeleton"]]  # as one_shot.modality_sample, IMU per sensor
        return fuse_samples(scale_parts(parts, fused_scaling), length="min")

    dml.modality_sample = fused_per_sensor  # ImageBank renders through the module's name

trunk_accuracies: list[float] = []  # --trunk-features: per run, the 1-NN accuracy on the trunk's features
if args.trunk_features:
    import lightning as L

    from thesis_lib.training.metric_learning import build_embedder, evaluate_split, fit_and_evaluate, representation

    def fit_spec_and_trunk(spec, images, labels, split, config, *, eval_images=None, val_split=None,
                           keep_embeddings=False):
        """As one_shot.fit_spec, then the trained trunk's features scored on the same split."""
        L.seed_everything(config.seed, workers=True, verbose=False)
        model = build_embedder(config, len(split.auxiliary_classes))
        run_ = fit_and_evaluate(images, labels, split, config, eval_images=eval_images, val_split=val_split, model=model)
        trunk_accuracies.append(evaluate_split(
            representation(model, "trunk"), images if eval_images is None else eval_images, labels, split,
            image_size=config.image_size, normalize=config.normalize,
            normalize_embeddings=config.normalize_embeddings).accuracy)
        if args.stage_features:
            score_stages(model.trunk, images if eval_images is None else eval_images, labels, split, config)
        return run_, None

    STAGE_SETS = {"l1": (1,), "l2": (2,), "l3": (3,), "l4": (4,), "l34": (3, 4), "l234": (2, 3, 4),
                  "l1234": (1, 2, 3, 4), "flat1": (-1,), "flat2": (-2,), "flat3": (-3,), "flat23": (-2, -3),
                  "flat234": (-2, -3, -4), "flat1+l4": (-1, 4), "flat2+l4": (-2, 4), "flat1+l34": (-1, 3, 4)}
    stage_accuracies: dict[str, list[float]] = {k: [] for k in STAGE_SETS}

    @torch.no_grad()
    def score_stages(trunk, images, labels, split, config):
        """Each ResNet stage's globally pooled output, L2-normalised, alone and concatenated."""
        from torch.nn import functional as F

        from thesis_lib.metrics.one_shot import one_shot_evaluate
        from thesis_lib.training.classification import SignalImageDataset

        def stages(idx):
            ds = SignalImageDataset(images, np.zeros(int(max(idx)) + 1, dtype=np.int64), idx,
                                    image_size=config.image_size, normalize=config.normalize)
            out = {k: [] for k in (1, 2, 3, 4, -1, -2, -3, -4)}

            def keep(k):  # one forward of the whole trunk gives all four stages (as StageFeatures, one each)
                def hook(module, inputs, h):
                    out[k].append(F.normalize(h.mean((2, 3)), dim=1))
                    out[-k].append(F.normalize(h.flatten(1), dim=1))  # no pooling: the stage's layout kept
                return getattr(trunk, f"layer{k}").register_forward_hook(hook)

            hooks = [keep(k) for k in (1, 2, 3, 4)]
            trunk.eval()
            try:
                for x, _, _ in torch.utils.data.DataLoader(ds, batch_size=64):
                    trunk(x)
            finally:
                for h in hooks:
                    h.remove()
            return {k: torch.cat(v) for k, v in out.items()}

        labels_ = np.asarray(labels)
        ref, qry = stages(split.references), stages(split.queries)
        for name, ks in STAGE_SETS.items():
            stage_accuracies[name].append(one_shot_evaluate(
                torch.cat([qry[k] for k in ks], 1), labels_[split.queries],
                torch.cat([ref[k] for k in ks], 1), labels_[split.references]).accuracy)

    dml.fit_spec = fit_spec_and_trunk  # recipe_search trains through the module's name

p = load_parts("04_one_shot_dml", "default")["search"]
named = {r["name"]: r for r in p["recipes"]}
SPEC_LOSS_FIELDS = dml.SPEC_LOSS_FIELDS
recipes = []
for item in args.recipe or [r["name"] for r in p["recipes"]]:
    entry = named.get(item)
    if entry is None:
        entry = yaml.safe_load(item)
        if not isinstance(entry, dict) or "name" not in entry:
            raise SystemExit(f"--recipe {item!r}: neither a recipe of the parameters ({list(named)}) "
                             "nor a YAML mapping with a name")
        unknown = set(entry) - {"name", "trunk", "weights_path", "image_size", "epochs"} - {
            f.name for f in dataclasses.fields(MetricLearningConfig)}
        if unknown:
            raise SystemExit(f"--recipe {entry['name']!r}: unknown field(s) {sorted(unknown)}")
    # the method's loss settings are the spec's (one_shot.spec_config applies RECIPES[method] over
    # the recipe's fields): passed as a recipe field they would be silently replaced
    entry = dict(entry)
    overrides = {k: entry.pop(k) for k in SPEC_LOSS_FIELDS if k in entry}
    recipes.append((dml.Recipe.from_params(entry), overrides))

# the notebook's base settings (its setup cell), from the parameters
trunk, weights, normalize = dml.trunk_from(p["trunk"], p["weights_path"])
config = MetricLearningConfig(trunk=trunk, weights_path=weights, normalize=normalize, optimizer=p["optimizer"],
                              lr=p["lr"], schedule=p["schedule"], max_epochs=p["epochs"], batch_size=p["batch_size"],
                              m_per_class=p["m_per_class"], selection=p["selection"],
                              recalibrate_bn=p["recalibrate_bn"], num_workers=0, accelerator="cpu", devices=1,
                              seed=p["seed"])
settings = dml.RunSettings(config, image_size=p["image_size"], val_classes=p["val_classes"], keep_embeddings=False,
                           fused_scaling=p["fused_scaling"],
                           inertial_scaling=args.inertial_scaling or p["inertial_scaling"])
utd = registry.open_dataset("utd_mhad", None, require_real=True, seed=p["seed"])
base_spec = dataclasses.replace(dml.search_spec(), modality=args.modality)
val_classes = args.val_classes or p["search_val_classes"]
draws = args.draws or p["search_draws"]
bank = dml.ImageBank(utd)
# --thigh-held-out: the auxiliary set's thigh actions in every draw, as one_shot.inertial_scaling_search
always = [c for c in dml.split_for(base_spec, utd).auxiliary_classes
          if c in protocols.PLACEMENT_CLASSES["thigh"]] if args.thigh_held_out else []
for recipe, overrides in recipes:
    spec = dataclasses.replace(base_spec, **overrides)
    t0 = time.perf_counter()
    trunk_accuracies.clear()
    if args.stage_features:
        for v in stage_accuracies.values():
            v.clear()
    res = dml.recipe_search(spec, utd, settings, [recipe], val_classes=val_classes, draws=draws, bank=bank,
                            always_held_out=always)[0]
    print(json.dumps({"recipe": recipe.name, "loss": overrides, "modality": args.modality, "train_classes": 23 - val_classes,
                      "val_classes": val_classes, "draws": list(draws), "mean": round(100 * res.mean, 1),
                      "std": round(100 * res.std, 1), "per_draw": [round(100 * a, 1) for a in res.accuracies],
                      "chance": round(100 / val_classes, 1), "seconds": round(time.perf_counter() - t0),
                      "threads": args.threads, "inertial_scaling": settings.inertial_scaling,
                      "thigh_held_out": args.thigh_held_out, "fused_per_sensor": args.fused_per_sensor,
                      **({"trunk_mean": round(100 * float(np.mean(trunk_accuracies)), 1),
                          "trunk_per_draw": [round(100 * a, 1) for a in trunk_accuracies]} if args.trunk_features else {}),
                      **({"stages": {k: [round(100 * float(np.mean(v)), 1), [round(100 * a, 1) for a in v]]
                                     for k, v in stage_accuracies.items()}} if args.stage_features else {})}),
          flush=True)
