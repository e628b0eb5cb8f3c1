"""Chapter 3 recipe probe over every training subject (validation only, never the test subjects).

The committed recipe search (notebook 02, part ``search``) holds out one training subject; the
Chapter 4 probe showed how much one held-out subject can sway a choice (23-80 % across folds). This
script trains each named recipe of ``params/02_cnn_action_recognition.yaml`` on three of the four
training subjects and scores the fourth, once per subject, on dense skeleton images (the search's
row, or another with ``--row``, at the recipe's image size or ``--image-size``), and prints one JSON
line per fit and a mean per recipe. Still to be folded into ``signal_images.recipe_search`` (a
``folds`` argument): notebook 02 was regenerated at 4011255 with the one-fold search, whose choice
the four-fold numbers below support (a tie with the runner-up, both well ahead of the previous one).

    python scripts/probe_signal_recipe.py "Lite2 ImageNet, 64 px, 40 epochs" [--folds 4] [--threads 1]
    python scripts/probe_signal_recipe.py "Lite0 ImageNet, 64 px, 40 epochs, lr 3e-3, wd 0.05" \
        --row "Ours (Sparse, Skeleton)" --image-size 128
    python scripts/probe_signal_recipe.py "Lite0 ImageNet, 64 px, 40 epochs, lr 3e-3, wd 0.05" \
        --row "Ours (Dense, Skeleton, AIS)" --ais p=0.25 --epochs 80

Measured on main at abbf228 (the default parameters, dense skeleton, one thread each, two side by
side; validation accuracy % with training subject 1 / 3 / 5 / 7 held out):
Lite0 ImageNet 64 px 40 epochs 86.0 / 84.3 / 83.3 / 90.7, mean 86.1 +- 2.9 (~4 min per fold);
Lite2 ImageNet 64 px 40 epochs 81.3 / 81.5 / 84.3 / 84.3, mean 82.8 +- 1.4 (~5 min per fold).
The subject-7 folds equal the committed one-fold search's 90.7 and 84.3 (it held out subject 7),
so the committed choice (Lite0) stands on all four folds, by 3.3 pp in the mean.

Recipe-field ablations of Lite0 ImageNet 64 px 40 epochs (``--set``), measured at 4cb8e47 on a
second machine (2-core AMD EPYC, one thread each; folds 1 / 3 / 5 / 7). The unchanged recipe gives
other digits there (90.7 / 78.7 / 80.6 / 88.9, mean 84.7 +- 5.2, against 86.0 / 84.3 / 83.3 / 90.7
above), so each field is compared with that machine's own baseline, fold by fold:
- ``recalibrate_bn=false``: 89.7 / 79.6 / 78.7 / 93.5, mean 85.4 +- 6.4 (paired -1.0 / +0.9 / -1.9 /
  +4.6): a tie; at 40 epochs of a pretrained trunk the running statistics have caught up.
- ``gradient_clip_val=null`` (the thesis's clipping at 0.5 off): 82.2 / 78.7 / 77.8 / 73.1, mean
  78.0 +- 3.2 (paired -8.5 / 0.0 / -2.8 / -15.8): the clipping matters.
- ``lr=0.003`` (peak of the one-cycle schedule, 3x): 90.7 / 83.3 / 83.3 / 88.9, mean 86.6 +- 3.3
  (paired 0.0 / +4.6 / +2.7 / 0.0): never worse, +1.8 in the mean, within two standard errors of
  the paired differences (2.3): the next candidate for the search.
- ``lr=0.006``: 92.5 / 84.3 / 81.5 / 78.7, mean 84.2 +- 5.2 (paired +1.8 / +5.6 / +0.9 / -10.2):
  past the optimum, one fold collapses.
- ``lr=0.003 weight_decay=0.05``: 87.9 / 88.9 / 84.3 / 96.3, mean 89.3 +- 4.4 (paired -2.8 / +10.2 /
  +3.7 / +7.4; +4.6, inside 2 SE = 5.5).
- Lite2 ImageNet 64 px 40 epochs at ``lr=0.003``: 92.5 / 88.0 / 86.1 / 90.7, mean 89.3 +- 2.5
  (paired with the Lite0 baseline +1.8 / +9.3 / +5.5 / +1.8: ahead on every fold, +4.6, beyond
  2 SE = 3.6; ~5 min per fold). At lr 1e-3 Lite2 lost to Lite0. This and the previous line became
  the two new candidates of notebook 02's search (regenerated at 4011255), which chose the Lite0 one.

Image resolution (``--image-size``), measured at 4011255 on the second machine with the recipe
notebook 02 now carries (Lite0 ImageNet 64 px 40 epochs, lr 3e-3, wd 0.05), one thread each, folds
1 / 3 / 5 / 7:
- ``--row "Ours (Sparse, Skeleton)"``: 64 px 86.9 / 82.4 / 73.1 / 74.1, mean 79.1 +- 5.8; 128 px
  91.6 / 89.8 / 86.1 / 82.4, mean 87.5 +- 3.5 (paired +4.7 / +7.4 / +13.0 / +8.3: ahead on every
  fold, +8.4, beyond 2 SE = 3.5), at 3.1x the time (~740 s per fold against ~240). A sparse image
  draws one line per signal, and at 64 px the 60 skeleton lines share 64 pixel rows: the likely
  source of the sparse skeleton rows' 8.4-8.5 pp gap on the test split (the thesis used 224 px),
  to be confirmed there by a sparse image size in notebook 02's search.
- ``--row "Ours (Dense, Inertial)"`` (folds 1 / 3 at 4011255, 5 / 7 at a54c854, both on a 2-core AMD EPYC): 64 px
  73.8 / 69.4 / 60.2 / 63.0, mean 66.6 +- 5.3; 128 px 70.1 / 79.6 / 75.9 / 75.0, mean 75.2 +- 3.4
  (paired -3.7 / +10.2 / +15.7 / +12.0: ahead on three of four folds, +8.6, at 2 SE = 8.5), ~640 s
  per fold against ~210. So the dense inertial rows' gap (4.9 pp on the test split) also points at
  resolution.
- Two folds each (held-out subjects 1 / 7, at 304b635, one thread each, two side by side):
  ``--row "Ours (Sparse, Fused)"`` 64 px 66.4 / 62.0, 128 px 68.2 / 69.4 (paired +1.8 / +7.4);
  ``--row "Ours (Sparse, Inertial)"`` 64 px 61.7 / 63.9, 128 px 69.2 / 74.1 (paired +7.5 / +10.2);
  ~640 s per 128 px fold against ~200.
  These Sparse Fused folds, and the Sparse Fused + AIS ones below, drew the fused images with the
  thesis's whole-image scaling, not the parts' ``fused_scaling: per_modality``: until 6314237 the probe
  passed no scaling to ``row_samples``. Remeasured at 6314237 on the parts' images (folds 1 / 7, one
  thread, two side by side, beside CI for part of it): Sparse Fused 64 px 86.0 / 74.1, 128 px 87.9 / 79.6
  (paired +1.9 / +5.5); Sparse Fused + AIS 64 px 78.5 / 77.8, 128 px 84.1 / 85.2 (paired +5.6 / +7.4),
  ~240 s per 64 px fold and ~1,020-1,170 s per 128 px fold. Both rows stay ahead at 128 px on both folds,
  so the parts' 128 px stands on the images they train.
- ``--row "Ours (Dense, Skeleton)"`` (at e0373ad on the second machine, four folds; the 64 px
  fold 1 repeated 87.9 to the digit, so the 64 px folds are the ones recorded above for
  ``lr=0.003 weight_decay=0.05``): 64 px 87.9 / 88.9 / 84.3 / 96.3, mean 89.3 +- 4.4; 128 px
  92.5 / 84.3 / 83.3 / 92.6, mean 88.2 +- 4.4 (paired +4.6 / -4.6 / -1.0 / -3.7, -1.2 +- 2.1 SE),
  ~750-900 s per fold against ~260. A dense image is one row per joint (x, y, z in RGB), so at
  64 px each of the 20 joints already has about three pixel rows: resolution does not explain the
  dense skeleton rows' gap (2.9 pp on the test split), unlike the sparse rows' 60 lines.
- ``--row "Ours (Dense, Skeleton, AIS)"`` (same machine, at c2d71fe, folds 1 / 7; before that
  commit this script trained AIS rows without AIS, so these are its first AIS measurements):
  64 px 88.8 / 88.9, 128 px 94.4 / 87.0 (paired +5.6 / -1.9): no clear gain from resolution either. Against the non-AIS row
  on the same folds, AIS is +0.9 / -7.4 at 64 px and +1.9 / -5.6 at 128 px. At 64 px on all four
  folds AIS gives 88.8 / 84.3 / 87.0 / 88.9, mean 87.2 +- 1.9, against 89.3 +- 4.4 without
  (paired +0.9 / -4.6 / +2.7 / -7.4, -2.1 +- 2.4 SE): a loss within noise, which points at the
  augmentation rather than the image size for the dense skeleton + AIS row's gap (4.6 pp on the
  test split, where AIS costs 1.5 pp against the non-AIS row).
AIS rows, measured at 564ffa4 plus this script's ``--ais`` / ``--epochs`` options on the second
machine (one thread each, two side by side; each compared with the same machine's folds above):
- ``--row "Ours (Sparse, Skeleton, AIS)" --image-size 128``: 88.8 / 89.8 / 80.6 / 87.0, mean 86.5 +- 3.6,
  against the non-AIS row at 128 px paired -2.8 / 0.0 / -5.5 / +4.6 (-0.9 +- 2.2 SE), ~700 s per fold.
  AIS adds nothing here at 40 epochs, where the thesis's AIS added 2.2 pp (91.1 -> 93.3).
- ``--row "Ours (Sparse, Inertial, AIS)" --subjects 1 7``: 64 px 60.7 / 68.5, 128 px 60.7 / 74.1
  (paired 0.0 / +5.6; the non-AIS row gained +7.5 / +10.2). AIS against no AIS: -1.0 / +4.6 at 64 px,
  -8.5 / 0.0 at 128 px.
- ``--row "Ours (Sparse, Fused, AIS)" --subjects 1 7``: 64 px 67.3 / 63.0, 128 px 75.7 / 69.4 (paired
  +8.4 / +6.4; the non-AIS row +1.8 / +7.4). AIS against no AIS: +0.9 / +1.0 at 64 px, +7.5 / 0.0 at
  128 px. So both sparse inertial-based AIS rows, which train at 64 px, point at resolution like their
  non-AIS rows: ~650-700 s per 128 px fold against ~210.
- ``--row "Ours (Dense, Skeleton, AIS)"`` at 64 px, four folds, which transform costs (against full AIS
  88.8 / 84.3 / 87.0 / 88.9 above): width stretch only (``--ais max_rotation=0 --ais perspective=0``)
  86.0 / 86.1 / 88.9 / 87.0, mean 87.0 +- 1.2 (paired -0.2 +- 1.2 SE against full AIS, -2.4 +- 2.8
  against no AIS); every transform at half the rate (``--ais p=0.25``) 90.7 / 89.8 / 83.3 / 91.7, mean
  88.9 +- 3.3 (+1.6 +- 1.9 against full AIS, -0.5 +- 1.6 against no AIS). No single transform is the
  cost: it scales with how often the images are augmented, as for a regulariser that the 40-epoch
  schedule leaves no time to pay off (the thesis trained >= 150 epochs).
- ``--epochs 80`` (the schedule scaled with it), dense skeleton at 64 px, four folds: without AIS
  91.6 / 86.1 / 80.6 / 92.6, mean 87.7 +- 4.8 (paired -1.6 +- 1.8 SE against 40 epochs: the schedule
  does not explain the dense skeleton gap either); with AIS 88.8 / 87.0 / 88.0 / 96.3, mean
  90.0 +- 3.7 (+2.8 +- 1.6 against AIS at 40 epochs, +2.3 +- 2.2 against no AIS at 80, +0.7 +- 1.2
  against the default's no AIS at 40). So AIS turns from a cost (-2.1 +- 2.4) to a gain once the
  schedule is doubled: the best dense skeleton setting measured, at ~400-560 s per fold against ~210.
- ``--row "Ours (Dense, Inertial)" --subjects 1 7 --image-size 128 --epochs 80``: 72.0 / 71.3 against
  70.1 / 75.0 at 40 epochs (+1.9 / -3.7), ~1,270-1,410 s per fold: no gain from the schedule.
- ``--row "Ours (Sparse, Skeleton, AIS)" --subjects 1 7 --image-size 128 --epochs 80`` (at 5af410e):
  90.7 / 84.3 against 88.8 / 87.0 with AIS at 40 epochs (+1.9 / -2.7) and 91.6 / 82.4 without AIS at
  40 (-0.9 / +1.9), ~1,960-1,990 s per fold beside another job: unlike dense skeleton, two folds show
  no clear gain from the longer schedule for this row. Folds 3 / 5 (at becc05f, one thread, beside
  notebook 04's utd part and CI): 95.4 / 88.9 against 89.8 / 80.6 with AIS at 40 epochs (+5.6 / +8.3)
  and 89.8 / 86.1 without AIS at 40 (+5.6 / +2.8), ~1,380-1,740 s per fold. Over four folds AIS at 80
  epochs gives 90.7 / 95.4 / 88.9 / 84.3, mean 89.8 +- 4.6, against AIS at 40 +3.3 +- 2.4 SE (beyond
  one SE, not two) and no AIS at 40 +2.4 +- 1.3 SE: the candidate for the row's gap (4.1 pp on the
  test split), at twice the part's 50 min. The default now trains it so, one seed per part
  (``sparse-skeleton-ais-s0`` to ``-s2``, pooled by ``compare``): on the test split 91.7 +- 1.4
  (seeds 93.0 / 90.2 / 91.9) against 89.2 +- 0.9 at 40 epochs (thesis 93.3).
- ``--row "Ours (Sparse, Skeleton)" --image-size 128 --epochs 80`` (at d7d9271, one thread each, two side
  by side, ~1,340-1,365 s per fold): 91.6 / 88.0 / 82.4 / 86.1, mean 87.0 +- 3.8, against 40 epochs'
  91.6 / 89.8 / 86.1 / 82.4 (paired 0.0 / -1.8 / -3.7 / +3.7, -0.5 +- 1.6 SE): the schedule does not
  explain the row without AIS's gap (4.3 pp on the test split, 3 seeds), and the part keeps 40 epochs.
  Against it, AIS at 80 epochs (above) is +2.8 +- 2.4 SE: at the doubled schedule AIS turns into a
  gain, as on dense skeleton.
Trunk (``--set arch=efficientnet_lite2``: ImageNet Lite2, B2's depth and width, in place of the
chosen recipe's Lite0), at 3f3e81f on the second machine, one thread each, two side by side:
- ``--row "Ours (Dense, Skeleton)"``, 64 px, four folds: 89.7 / 90.7 / 93.5 / 93.5, mean 91.9 +- 1.7,
  against Lite0's 87.9 / 88.9 / 84.3 / 96.3 above (paired +1.8 / +1.8 / +9.2 / -2.8, +2.5 +- 2.5 SE:
  ahead on three of four folds, by one standard error), ~340-430 s per fold against ~260. The default's
  dense-skeleton part trains Lite2 since.
- ``--row "Ours (Dense, Inertial)" --image-size 128 --subjects 1 7``: 72.0 / 75.0 against Lite0's
  70.1 / 75.0 (paired +1.9 / 0.0), ~1,060-1,170 s per fold against ~640: no clear gain from the trunk,
  so the Lite0 stand-in does not explain the dense inertial rows' gap on these folds either.
- ``--row "Ours (Dense, Skeleton, AIS)" --epochs 80 --subjects 1 7`` (at 4ea0ff1, one thread, beside
  notebook 04's search): 96.3 / 97.2 against Lite0's 88.8 / 96.3 at 80 epochs (paired +7.5 / +0.9:
  ahead on both), ~600 s per fold. The default's dense-skeleton-ais part trains Lite2 since.
- ``--row "Ours (Sparse, Skeleton, AIS)" --image-size 128 --subjects 1 7`` (at 95f2f09, 40 epochs, beside
  notebook 04's parts): 87.9 / 88.9 against Lite0's 88.8 / 87.0 (paired -0.9 / +1.9), ~870-1,140 s per
  fold: no clear gain from the trunk, so Lite0 stays for the sparse skeleton + AIS row.
- ``--row "Ours (Sparse, Skeleton)" --image-size 128 --subjects 1 7`` (at ca09805, one thread, beside two
  notebook 02 parts): 80.4 / 83.3 against Lite0's 91.6 / 82.4 at 128 px (paired -11.2 / +0.9),
  ~1,540-1,860 s per fold: not the trunk either; the row without AIS keeps Lite0. At the thesis's
  224 px (``--image-size 224 --subjects 1`` and ``7``, Lite0, at ca09805, two side by side beside two
  notebook 02 parts): 85.0 / 87.0 against 128 px's 91.6 / 82.4 (paired -6.6 / +4.6), ~3,840-3,910 s
  per fold: no clear gain past 128 px, so the resolution short of the thesis's does not explain the
  row's gap either (4.3 pp on the test split, 3 seeds).
Representation (``--render FIELD=VALUE``: a renderer parameter of the row's images), ``--row "Ours
(Sparse, Skeleton)"`` at 64 px, four folds, at 9bda6f1 (one thread, beside notebook-04 probes; the
unchanged images repeated the 64 px folds above to the digit, 86.9 / 82.4 / 73.1 / 74.1):
- ``reduce=false`` (no signal reduction, §3.3.1; all 60 joint axes drawn, where the reduction keeps
  ~18 % of them and flattens the rest): 77.6 / 74.1 / 64.8 / 78.7, mean 73.8 +- 5.5 (paired -9.3 /
  -8.3 / -8.3 / +4.6, -5.3 +- 3.5 SE): the thesis's reduction helps and is not the gap. (The public
  code's UTD-MHAD skeleton config points at images named ``..._no_attention_filter_0.2``.)
- ``center=true`` (each signal's mean subtracted first, the public code's best variant; drawn pixels
  14 -> 24 % of a sample image): 86.9 / 81.5 / 80.6 / 78.7, mean 81.9 +- 3.1 (paired 0.0 / -0.9 /
  +7.5 / +4.6, +2.8 +- 2.0 SE); at the row's 128 px (``--image-size 128``, two jobs side by side,
  ~820-1,160 s per fold) 91.6 / 88.0 / 82.4 / 80.6, mean 85.7 +- 4.4, against 91.6 / 89.8 / 86.1 / 82.4
  (paired 0.0 / -1.8 / -3.7 / -1.8, -1.8 +- 0.8 SE): the gain at 64 px does not carry to 128 px.
- ``thickness=2`` (lines two pixels wide) at the row's 128 px (``--image-size 128``, four folds, at
  b364f89 / 1ac8aeb on the AVX-512 EPYC, one thread, two jobs side by side, ~410-520 s per fold):
  94.4 / 88.0 / 81.5 / 83.3, mean 86.8, against 89.7 / 86.1 / 78.7 / 91.7, mean 86.6, for the unchanged
  images on the same machine (paired +4.7 / +1.9 / +2.8 / -8.4, +0.3 +- 2.9 SE): no gain. The
  unchanged folds themselves differ from the AVX2 machine's 91.6 / 89.8 / 86.1 / 82.4 by -1.9 / -3.7 /
  -7.4 / +9.3, so on this row one fold moves by up to 9 pp between CPUs, and a lead of a few points
  on two folds is noise.
So neither the signal reduction, centering nor the line width explains the sparse skeleton row's gap (4.3 pp on the
test split, 3 seeds), after the schedule, the trunk and the resolution; beyond the thesis's checkpoint
selection on the test subjects (+1.7 of it: ``scripts/probe_signal_selection.py``), its cause is still open.
Sensor scaling (``--per-sensor``), ``--row "Ours (Dense, Inertial)" --image-size 128 --subjects 1`` and
``7``, at aaf0708, two jobs side by side, ~680-730 s per fold: under the thesis's whole-image scaling the
accelerometer (std ~0.6 g) shares the colour range with the gyroscope (std ~100-140 deg/s), so its
row of the dense image is nearly constant. Each sensor mapped to [0, 1] first: 83.2 / 79.6 against
70.1 / 75.0 unchanged (rerun beside them, the folds above to the digit; paired +13.1 / +4.6). The
first measured lead on the dense inertial row's gap (3.5 pp on the test split): ahead on both folds,
held-out subject 3 (beside CI, against the 128 px fold above) 86.1 against 79.6 (+6.5), subject 5
(at f22a627, beside notebook 04's parts) 79.6 against 75.9 (+3.7): over the four folds 82.1 against
75.2, paired +7.0 +- 2.1 SE, ahead on every fold. Still to be confirmed on the test split, where it
needs an inertial scaling parameter in notebook 02 (a rerun of its parts); the inertial images of
Chapter 5 share the same scaling (``scripts/probe_one_shot_recipe.py --per-sensor``).
Batch-norm recalibration (``--running-bn-too``: the same training scored with and without it),
``--row "Ours (Sparse, Skeleton)" --image-size 128 --subjects 1 3`` and ``5 7``, at 439a029, two jobs
side by side, ~640-750 s per fold: recalibrated 91.6 / 89.8 / 86.1 / 82.4 (the folds above to the
digit), with the running statistics 86.9 / 87.0 / 83.3 / 84.3: paired -4.7 / -2.8 / -2.8 / +1.9,
-2.1 +- 1.4 SE, behind on three of four folds. The test split had pointed the other way (+0.9 without
recalibration, ``scripts/probe_signal_selection.py``); the held-out subjects decide, and the
recalibration stays.
Every sparse row and dense inertial favour 128 px, so notebook 02's search should choose the image
size per representation, at 3x the training time of the rows that take it. Until it does, the default's
parts carry the measured sizes: sparse skeleton and dense inertial at 128 px (regenerated at 709eb90:
on the test split sparse skeleton 82.6 -> 89.1 and + AIS 84.9 -> 89.2 +- 0.9, dense inertial
80.0 +- 2.8 -> 81.4 +- 0.9 and + AIS 80.9 -> 83.0), then sparse fused and sparse inertial at 128 px
(b563e75, 5af410e: sparse fused 77.2 -> 87.4 and + AIS 81.4 +- 2.1 -> 87.8 +- 1.0, sparse inertial
72.6 -> 74.4 and + AIS 75.3 +- 1.1 -> 79.8 +- 1.9).
"""
import argparse
import copy
import dataclasses
import inspect
import json
import tempfile
import time

import lightning as L
import numpy as np
import torch

from thesis_lib.config import results_dir
from thesis_lib.data import registry
from thesis_lib.experiments import signal_images as si
from thesis_lib.experiments.fusion_gcn import subject_folds
from thesis_lib.params import load_parts
from thesis_lib import representations
from thesis_lib.representations.augment import AIS
from thesis_lib.representations.cache import RepresentationCache
from thesis_lib.representations.cli import parse_params
from thesis_lib.representations.sensor_scaling import per_sensor

from _diagnostics import loader_accuracy, preserved_random_state

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("recipes", nargs="+", help="recipe names from the base parameters' `recipes`")
ap.add_argument("--folds", type=int, default=None, help="held-out training subjects (default: all)")
ap.add_argument("--subjects", type=int, nargs="+", default=None,
                help="only the folds that hold out these training subjects (e.g. 7: the committed search's fold)")
ap.add_argument("--threads", type=int, default=1, help="torch CPU threads (default 1)")
ap.add_argument("--row", default="Ours (Dense, Skeleton)", help="Table 3.4 row (default: the search's)")
ap.add_argument("--image-size", type=int, default=None,
                help="image side in px instead of each recipe's own (a resolution ablation)")
ap.add_argument("--epochs", type=int, default=None,
                help="epochs instead of each recipe's own, the schedule scaled with them (a schedule ablation)")
ap.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                help="override one TrainConfig field of every named recipe (YAML value, e.g. lr=0.003, "
                     "recalibrate_bn=false, gradient_clip_val=null); repeatable: a recipe-field ablation")
ap.add_argument("--render", action="append", default=[], metavar="FIELD=VALUE",
                help="override one parameter of the row's renderer (e.g. center=true, reduce=false, thickness=2, "
                     "normalise=signal for sparse images); repeatable: a representation ablation")
ap.add_argument("--per-sensor", action="store_true",
                help="inertial rows: map the accelerometer (channels 0-2, g) and the gyroscope (3-5, deg/s) "
                     "each to [0, 1] before rendering, as fused_scaling=per_modality does for the fused rows "
                     "(the whole-image scaling leaves the accelerometer under 1 %% of the range)")
ap.add_argument("--running-bn-too", action="store_true",
                help="also score each fold's final network with its running batch-norm statistics, as "
                     "recalibrate_bn=false would, from the same training (a paired comparison)")
ap.add_argument("--ais", action="append", default=[], metavar="FIELD=VALUE",
                help="override one AIS parameter of an AIS row (e.g. p=0.25, max_rotation=0, perspective=0); "
                     "repeatable: an augmentation ablation")
args = ap.parse_args()
torch.set_num_threads(args.threads)

p = load_parts("02_cnn_action_recognition", "default")["search"]
known = {r["name"]: si.Recipe.from_params(r) for r in p["recipes"]}
missing = [n for n in args.recipes if n not in known]
if missing:
    raise SystemExit(f"unknown recipe(s) {missing}; the parameters name {list(known)}")


def field_values(items, flag, allowed, what):
    """``FIELD=VALUE`` arguments as a dict of YAML values, refusing a FIELD outside ``allowed``."""
    try:
        values = parse_params(items, flag)
    except ValueError as err:
        raise SystemExit(str(err)) from None
    unknown = [key for key in values if key not in allowed]
    if unknown:
        hint = " (epochs is the recipe's: use --epochs)" if "epochs" in unknown else ""
        raise SystemExit(f"{flag} {unknown}: expected FIELD=VALUE with FIELD {what}{hint}")
    return values


overrides = field_values(args.set, "--set", {f.name for f in dataclasses.fields(si.TrainConfig)},
                         "a TrainConfig field")
ais_overrides = field_values(args.ais, "--ais", {f.name for f in dataclasses.fields(AIS)} - {"fill"},
                             "an AIS parameter other than fill")
spec = next(r for r in si.select_rows("3.4", [args.row]))
# Table 3.4's representations are modules of that name with a render(sample, **params)
renderer = inspect.signature(getattr(representations, spec.representation).render).parameters
render_overrides = field_values(args.render, "--render", set(renderer) - {"sample"},
                                f"a parameter of the {spec.representation} renderer")
common = dict(optimizer=p["optimizer"], lr=p["lr"], lr_step_epochs=p["lr_step_epochs"], batch_size=p["batch_size"],
              accelerator="cpu", devices=1, num_workers=0, weights_path=p["weights_path"], seed=p["seed"],
              recalibrate_bn=p["recalibrate_bn"], schedule=p["schedule"], weight_decay=p["weight_decay"],
              arch=p["arch"])
cfg = si.train_config(epochs=p["epochs"], selection="last", **common)
utd = si.prepare(registry.open_dataset("utd_mhad", None, require_real=True), "cross_subject",
                 per_class=p["utd_per_class"])
if ais_overrides and not spec.ais:
    raise SystemExit(f"--ais needs an AIS row; {args.row!r} trains without AIS")
# as notebook 02: AIS rows augment, others not
augment = si.ais_for(spec.representation, spec.ais, **ais_overrides)
# fused rows as the parts draw them, with the parameters' fused_scaling (per_modality); until 6314237
# the probe drew them with row_samples' default, the thesis's whole-image scaling (see the docstring)
samples, prereduced = si.row_samples(utd.records, spec, p["fused_scaling"])
cache_id = si._cache_id(utd, spec, p["fused_scaling"])
if args.per_sensor:
    if spec.modality != "inertial":
        raise SystemExit(f"--per-sensor needs an inertial row; {args.row!r} draws {spec.modality}")
    samples = [per_sensor(s) for s in samples]
    cache_id += "/per_sensor"  # other samples: a cache entry of their own
running_bn: list[float] = []  # --running-bn-too: per fit, the held-out accuracy (%) without recalibration


class FinalRunningBN(L.Callback):
    """The final network's held-out accuracy with the running statistics, before fit_and_test recalibrates."""

    def on_train_epoch_end(self, trainer, pl_module):
        if trainer.current_epoch != trainer.max_epochs - 1:
            return
        with preserved_random_state():  # the loader's draw is not the training's
            # the test split is here the held-out training subject
            running_bn.append(loader_accuracy(copy.deepcopy(pl_module.net), trainer.datamodule.test_dataloader()))


if args.running_bn_too:
    library_fit = si.fit_and_test
    si.fit_and_test = lambda dm, config, **kw: library_fit(dm, config, **kw, callbacks=[FinalRunningBN()])
folds = subject_folds(utd, args.folds)  # each training subject held out once, as Chapter 4's probe
if args.subjects:
    folds = [(fit, val) for fit, val in folds if int(np.unique(utd.groups[val])[0]) in args.subjects]
    if not folds:
        raise SystemExit(f"--subjects {args.subjects}: no such held-out training subject")
with tempfile.TemporaryDirectory() as logs:
    for name in args.recipes:
        recipe = known[name]
        if args.image_size is not None:
            recipe = dataclasses.replace(recipe, image_size=args.image_size)
        if args.epochs is not None:
            recipe = dataclasses.replace(recipe, epochs=args.epochs)
        # the row's renderer parameters (si.build_images's), with any ablated ones: their own cache entry
        params = {**si.image_params(spec.representation, recipe.image_size, prereduced), **render_overrides}
        images = RepresentationCache(results_dir("default") / "cache" / "representations").build(
            samples, spec.representation, params, cache_id, progress=False)
        run_cfg = dataclasses.replace(recipe.config(cfg), **overrides)
        # every line names its run
        tag = {"recipe": name, "set": overrides, "image_size": recipe.image_size, "epochs": recipe.epochs, "ais": spec.ais,
               "ais_set": ais_overrides, "render_set": render_overrides,
               "per_sensor": args.per_sensor}
        scores = []
        for fit, val in folds:
            s = int(np.unique(utd.groups[val])[0])
            t0 = time.perf_counter()
            res = si.run_row(f"probe {name} s{s}", images, utd.labels, fit, [], val, run_cfg, seeds=[p["seed"]],
                             log_dir=logs, image_size=recipe.image_size, num_classes=utd.num_classes,
                             augment=augment, class_names=utd.class_names)
            scores.append(100 * res.metrics_mean["accuracy"])
            print(json.dumps({**tag, "held_out_subject": s, "fit": len(fit), "val": len(val),
                              "val_accuracy": round(scores[-1], 1),
                              **({"val_accuracy_running_bn": round(running_bn[-1], 1)} if args.running_bn_too else {}),
                              "seconds": round(time.perf_counter() - t0)}),
                  flush=True)
        print(json.dumps({**tag, "row": args.row, "folds": len(scores),
                          "mean": round(float(np.mean(scores)), 1), "std": round(float(np.std(scores)), 1),
                          "threads": args.threads}), flush=True)
