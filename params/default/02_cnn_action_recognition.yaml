# default (CPU, 2 cores, one thread per part, about 5 h 20 min of core time in four parts): the base
# (params/02_cnn_action_recognition.yaml) is this profile; its header lists the deviations from the
# thesis protocol. Part `search` chooses the recipe and the fused scaling on training subjects held
# out of the training split and runs BasicMotions with that recipe; the three training parts carry
# its choice (ImageNet Lite0, 64 px, 40 epochs, peak lr 3e-3, weight decay 0.05; per-modality
# scaling of the fused rows), which a test checks against the committed search tables.
# Image size per representation: the sparse skeleton and the dense inertial images train at 128 px,
# measured on held-out training subjects with that recipe (scripts/probe_signal_recipe.py
# --image-size 128, folds 1/3/5/7; its docstring has the numbers): sparse skeleton 87.5 +- 3.5 vs
# 79.1 +- 5.8 at 64 px (ahead on every fold), dense inertial 75.2 +- 3.4 vs 66.6 +- 5.3 (ahead on
# three of four). The other rows stay at 64 px (sparse fused / inertial were measured on two folds
# only, ahead there too; at 3x the time per row they wait for the search to choose the size).
# Those two parts therefore ran 1 h 57 min and 2 h 08 min (one thread each, side by side), over the
# hour of the others: to be split per representation when the search chooses the sizes.
# `regenerate --only 02.fused` reruns one part. One thread each, so that two parts can run side by
# side on the 2 cores.
profile: default
parts:
  search: {rows: [], threads: 1}   # recipe search + fused-scaling ablation + BasicMotions, ~30 min
  skeleton: &train                 # 8 runs (3 seeds on the two rows Table 3.11 repeats, 1 on the others), 1 h 57 min
    rows: ["Ours (Sparse, Skeleton)", "Ours (Sparse, Skeleton, AIS)", "Ours (Dense, Skeleton)", "Ours (Dense, Skeleton, AIS)"]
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
  inertial:                        # 2 h 08 min
    <<: *train
    rows: ["Ours (Sparse, Inertial)", "Ours (Sparse, Inertial, AIS)", "Ours (Dense, Inertial)", "Ours (Dense, Inertial, AIS)"]
    image_size: {sparse: 64, dense: 128}   # dense inertial at 128 px (header)
  fused:                           # ~40 min
    <<: *train
    image_size: {sparse: 64, dense: 64}
    rows: ["Ours (Sparse, Fused)", "Ours (Sparse, Fused, AIS)", "Ours (Dense, Fused)", "Ours (Dense, Fused, AIS)"]
