# default (CPU, 2 cores, one thread per part, about 12 h of core time in twenty-three parts): the base
# (params/02_cnn_action_recognition.yaml) is this profile; its header lists the deviations from the
# thesis protocol. Part `search` chooses the recipe and the fused scaling on training subjects held
# out of the training split and runs BasicMotions with that recipe; the training parts carry its
# choice (ImageNet Lite0, 64 px, 40 epochs, peak lr 3e-3, weight decay 0.05; per-modality scaling
# of the fused rows), which a test checks against the committed search tables.
# Image size per representation, measured on held-out training subjects with that recipe
# (scripts/probe_signal_recipe.py --image-size 128; its docstring has the numbers): every sparse
# image and the dense inertial ones train at 128 px (folds 1/3/5/7: sparse skeleton 87.5 +- 3.5
# vs 79.1 +- 5.8 at 64 px, ahead on every fold; dense inertial 75.2 +- 3.4 vs 66.6 +- 5.3, ahead on
# three of four; sparse inertial and fused on folds 1/7, ahead on both for all four rows: part
# comments). The dense skeleton and fused images stay at 64 px.
# Epochs: the search's 40 everywhere but the two skeleton + AIS rows, which train 80 (the schedule
# scaled with it), each measured ahead of AIS at 40 epochs on four held-out subjects (dense +2.8 +- 1.6
# SE, sparse +3.3 +- 2.4 SE: part comments).
# Trunk: the search's Lite0 everywhere but the two dense skeleton rows, which train ImageNet Lite2,
# measured ahead on three of four held-out subjects without AIS (+2.5 +- 2.5 SE) and on both tried
# with AIS at 80 epochs (+7.5 / +0.9: part comments).
# Measured wall times (one thread each, two parts side by side unless said; results/default/records/
# has each part's): sparse-skeleton 45 min (3 seeds, alone), sparse-skeleton-ais-s0/-s1/-s2 54 min each
# (three side by side), dense-skeleton 23 min (Lite2), dense-skeleton-ais-s0/-s1/-s2 21 min each (80 epochs, Lite2,
# three side by side; the earlier one-seed part took 13 min; the
# skeleton rows took 1 h 57 min as one part), sparse-inertial 20 min, sparse-inertial-ais 51 min,
# dense-inertial 1 h 10 min, sparse-fused 13 min, sparse-fused-ais 44 min, dense-fused 18 min; the
# seed-1/2 parts of the four one-seed rows, two side by side beside two probe jobs: sparse-inertial-s1/-s2
# 24 min each, dense-inertial-ais-s1/-s2 26-29 min, sparse-fused-s1/-s2 29-30 min, dense-fused-ais-s1/-s2
# 9-11 min.
# `regenerate --only 02.dense-fused` reruns one part.
profile: default
parts:
  search: {rows: [], threads: 1}   # recipe search + fused-scaling ablation + BasicMotions, ~30 min
  # The skeleton rows in four parts (one of 1 h 57 min before), so that each fits the hour and a
  # schedule change for one row stales only its part.
  # Sparse skeleton: 3 runs at 128 px, though Table 3.11 does not repeat the row: its 1 seed lay
  # 2.0 pp below the thesis, the target's edge; 3 seeds gave 86.8 +- 2.0 (89.1 / 86.0 / 85.3). The anchor
  # `train` is the inner mapping, so the other parts do not inherit the seeds.
  sparse-skeleton:
    <<: &train
      rows: ["Ours (Sparse, Skeleton)"]
      recipes: []
      arch: efficientnet_lite0
      weights_path: imagenet
      epochs: 40
      lr: 0.003
      weight_decay: 0.05
      image_size: {sparse: 128, dense: 64}   # sparse skeleton at 128 px (header: measured on held-out subjects)
      fused_scaling: per_modality
      fused_ablation_seeds: []
      basic_motions: false
      threads: 1
    non_headline_seeds: null       # null: the base's `seeds` (3)
  # Sparse skeleton + AIS: 80 epochs, measured ahead of 40 on held-out subjects 1/3/5/7 (+1.9 / +5.6 /
  # +8.3 / -2.7, +3.3 +- 2.4 SE: scripts/probe_signal_recipe.py docstring). Its 3 runs take ~1 h 40 min,
  # past the hour a part may take, so each seed is a part of its own (~35 min); `compare` pools the
  # three parts' cells into the row's mean and std over seeds 0-2 (thesis_lib/thesis/shards.py).
  sparse-skeleton-ais-s0:          # seed 0 of 3, 128 px, 80 epochs
    <<: *train
    rows: ["Ours (Sparse, Skeleton, AIS)"]
    epochs: 80
    seeds: [0]
  sparse-skeleton-ais-s1:          # seed 1 of 3
    <<: *train
    rows: ["Ours (Sparse, Skeleton, AIS)"]
    epochs: 80
    seeds: [1]
  sparse-skeleton-ais-s2:          # seed 2 of 3
    <<: *train
    rows: ["Ours (Sparse, Skeleton, AIS)"]
    epochs: 80
    seeds: [2]
  # Dense skeleton with ImageNet Lite2 (B2's depth and width, the closer stand-in for the thesis's
  # B2) instead of the search's Lite0: on held-out subjects 1/3/5/7 (probe_signal_recipe.py --row
  # "Ours (Dense, Skeleton)" --set arch=efficientnet_lite2, at 3f3e81f) 89.7 / 90.7 / 93.5 / 93.5,
  # mean 91.9 +- 1.7, against Lite0's 87.9 / 88.9 / 84.3 / 96.3, 89.3 +- 4.4 (paired +2.5 +- 2.5 SE,
  # ahead on three of four folds: a lead of one standard error, the weakest of the measured
  # exceptions), ~340-430 s per fold against ~260.
  dense-skeleton:                  # 3 runs at 64 px with Lite2
    <<: *train
    image_size: {sparse: 64, dense: 64}
    arch: efficientnet_lite2
    rows: ["Ours (Dense, Skeleton)"]
  # Dense skeleton + AIS at 80 epochs: on held-out subjects 1/3/5/7 (probe_signal_recipe.py --row
  # "Ours (Dense, Skeleton, AIS)" --epochs 80) 88.8 / 87.0 / 88.0 / 96.3, mean 90.0 +- 3.7, against
  # AIS at 40 epochs +2.8 +- 1.6 SE and against no AIS at 80 +2.3 +- 2.2: AIS pays off once the
  # schedule leaves it time; at 40 epochs it cost -2.1 +- 2.4.
  # and with ImageNet Lite2, as dense skeleton (above): on held-out subjects 1 / 7 at 80 epochs
  # (--set arch=efficientnet_lite2 --epochs 80) 96.3 / 97.2 against Lite0's 88.8 / 96.3
  # (paired +7.5 / +0.9: ahead on both), ~600 s per fold.
  # 3 runs at 64 px and 80 epochs with Lite2, though Table 3.11 does not repeat the row (its 1 seed,
  # 95.6, lay 3.8 pp above the thesis): one seed per part (~13 min alone), pooled by `compare`, so the
  # three run side by side; 3 seeds gave 94.6 +- 1.2 (95.6 / 94.9 / 93.3).
  dense-skeleton-ais-s0:           # seed 0 of 3
    <<: &dense_skeleton_ais
      <<: *train
      image_size: {sparse: 64, dense: 64}
      epochs: 80
      arch: efficientnet_lite2
      rows: ["Ours (Dense, Skeleton, AIS)"]
      non_headline_seeds: null     # the row's seeds are this part's `seeds`
    seeds: [0]
  dense-skeleton-ais-s1:           # seed 1 of 3
    <<: *dense_skeleton_ais
    seeds: [1]
  dense-skeleton-ais-s2:           # seed 2 of 3
    <<: *dense_skeleton_ais
    seeds: [2]
  # The inertial rows in three parts: the sparse ones train at 128 px, measured ahead of 64 px on
  # both held-out subjects (scripts/probe_signal_recipe.py --image-size 128 --subjects 1 7:
  # Sparse Inertial +7.5 / +10.2, Sparse Inertial + AIS 0.0 / +5.6 pp); the dense ones at 128 px
  # as before (header).
  sparse-inertial:                 # 1 run at 128 px
    <<: *train
    image_size: {sparse: 128, dense: 64}
    rows: ["Ours (Sparse, Inertial)"]
  # Seeds 1 and 2 of the rows Table 3.11 does not repeat, each a part of its own, so that the
  # parts that ran seed 0 (`non_headline_seeds`) stay as they ran; `compare` pools the three cells
  # (thesis_lib/thesis/shards.py). Seeds 0 / 1 / 2: sparse inertial 74.4 / 77.0 / 77.7, dense
  # inertial + AIS 83.0 / 87.0 / 80.2, sparse fused 87.4 / 84.4 / 90.5, dense fused + AIS
  # 93.5 / 88.1 / 88.8 (test split, final epoch).
  sparse-inertial-s1:              # seed 1 of 3
    <<: &sparse_inertial
      <<: *train
      image_size: {sparse: 128, dense: 64}
      rows: ["Ours (Sparse, Inertial)"]
      non_headline_seeds: null     # the row's seeds are this part's `seeds`
    seeds: [1]
  sparse-inertial-s2:              # seed 2 of 3
    <<: *sparse_inertial
    seeds: [2]
  sparse-inertial-ais:             # 3 runs at 128 px
    <<: *train
    image_size: {sparse: 128, dense: 64}
    rows: ["Ours (Sparse, Inertial, AIS)"]
  dense-inertial:                  # 4 runs at 128 px
    <<: *train
    image_size: {sparse: 64, dense: 128}
    rows: ["Ours (Dense, Inertial)", "Ours (Dense, Inertial, AIS)"]
  dense-inertial-ais-s1:           # seed 1 of 3 of the AIS row (seed 0 in `dense-inertial`)
    <<: &dense_inertial_ais
      <<: *train
      image_size: {sparse: 64, dense: 128}
      rows: ["Ours (Dense, Inertial, AIS)"]
      non_headline_seeds: null
    seeds: [1]
  dense-inertial-ais-s2:           # seed 2 of 3
    <<: *dense_inertial_ais
    seeds: [2]
  # The fused rows in three parts: their sparse images train at 128 px, measured ahead of 64 px on
  # both held-out subjects on the per-modality images they train (scripts/probe_signal_recipe.py
  # --image-size 128 --subjects 1 7: Sparse Fused +1.9 / +5.5, Sparse Fused + AIS +5.6 / +7.4 pp; the
  # first folds, +1.8 / +7.4 and +8.4 / +6.4, were drawn with the whole-image scaling by a probe fault).
  sparse-fused:                    # 1 run at 128 px
    <<: *train
    image_size: {sparse: 128, dense: 64}
    rows: ["Ours (Sparse, Fused)"]
  sparse-fused-s1:                 # seed 1 of 3 (seed 0 in `sparse-fused`)
    <<: &sparse_fused
      <<: *train
      image_size: {sparse: 128, dense: 64}
      rows: ["Ours (Sparse, Fused)"]
      non_headline_seeds: null
    seeds: [1]
  sparse-fused-s2:                 # seed 2 of 3
    <<: *sparse_fused
    seeds: [2]
  sparse-fused-ais:                # 3 runs at 128 px
    <<: *train
    image_size: {sparse: 128, dense: 64}
    rows: ["Ours (Sparse, Fused, AIS)"]
  dense-fused:                     # 4 runs at 64 px
    <<: *train
    image_size: {sparse: 64, dense: 64}
    rows: ["Ours (Dense, Fused)", "Ours (Dense, Fused, AIS)"]
  dense-fused-ais-s1:              # seed 1 of 3 of the AIS row (seed 0 in `dense-fused`)
    <<: &dense_fused_ais
      <<: *train
      image_size: {sparse: 64, dense: 64}
      rows: ["Ours (Dense, Fused, AIS)"]
      non_headline_seeds: null
    seeds: [1]
  dense-fused-ais-s2:              # seed 2 of 3
    <<: *dense_fused_ais
    seeds: [2]
