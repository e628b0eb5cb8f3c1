# default (CPU, 2 cores, one thread per part, about 2 h in four parts of under an hour): the base
# (params/02_cnn_action_recognition.yaml) is this profile; its header lists the deviations from the
# thesis protocol. Part `search` chooses the recipe and the fused scaling on training subjects held
# out of the training split and runs BasicMotions with that recipe; the three training parts carry
# its choice (ImageNet Lite0, 64 px, 40 epochs, peak lr 3e-3, weight decay 0.05; per-modality
# scaling of the fused rows), which a test checks against the committed search tables.
# `regenerate --only 02.fused` reruns one part. One thread each, so that two parts can run side by
# side on the 2 cores.
profile: default
parts:
  search: {rows: [], threads: 1}   # recipe search + fused-scaling ablation + BasicMotions, ~30 min
  skeleton: &train                 # 8 runs (3 seeds on the two rows Table 3.11 repeats, 1 on the others), ~40 min
    rows: ["Ours (Sparse, Skeleton)", "Ours (Sparse, Skeleton, AIS)", "Ours (Dense, Skeleton)", "Ours (Dense, Skeleton, AIS)"]
    recipes: []
    arch: efficientnet_lite0
    weights_path: imagenet
    epochs: 40
    lr: 0.003
    weight_decay: 0.05
    image_size: {sparse: 64, dense: 64}
    fused_scaling: per_modality
    fused_ablation_seeds: []
    basic_motions: false
    threads: 1
  inertial:
    <<: *train
    rows: ["Ours (Sparse, Inertial)", "Ours (Sparse, Inertial, AIS)", "Ours (Dense, Inertial)", "Ours (Dense, Inertial, AIS)"]
  fused:
    <<: *train
    rows: ["Ours (Sparse, Fused)", "Ours (Sparse, Fused, AIS)", "Ours (Dense, Fused)", "Ours (Dense, Fused, AIS)"]
