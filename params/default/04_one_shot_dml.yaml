# default (CPU, 2 cores, one thread, in seven parts): the base (params/04_one_shot_dml.yaml) is this
# profile; its header lists the deviations from the thesis. The searches run once each (`search`: the
# recipe; `epochs`: the recipe's epochs at 3, 7 and 11 auxiliary classes; `modality`: the fused scaling
# and the inertial images' size and scaling, with the recipe's choice); the training parts carry their choices. `regenerate --only 04.utd` (or 04.search, 04.modality,
# 04.epochs, 04.draws, 04.transfer, 04.ntu) reruns one part; each fits in an hour on one core.
profile: default
threads: 1                     # one thread: measured that way, and leaves a core for a second job
parts:
  search: {tables: [], draw_tables: [], epochs_search_sizes: [], modality_search: false}  # the recipe search, 54 min (1 h 16 min with the next
  # part's tables, before they had a part of their own)
  # The training parts carry the search's choice (results/default/tables/5_recipe_search.md, a test
  # checks it): "ResNet-18 random, 32 px, 10 ep", the best mean over six held-out draws (70.4 %; the
  # 20-epoch recipe 69.3, paired -1.1 +- 1.4 SE). The base's fixed recipe is what a run without a
  # search trains; it is left as it is, since the search part inherits it and a change would stale it.
  utd:                             # real UTD-MHAD, Table 5.3 + its pixel baseline and read-outs
    <<: &train
      tables: ["5.3"]
      draw_tables: []              # the class draws are the `draws` part's
      recipes: []
      trunk: resnet18
      weights_path: null
      image_size: 32
      epochs: 10
      epochs_search_sizes: []
      modality_search: false
      # One-shot on the trunk's pooled features, not the embedding the perceptron maps them to: measured
      # on held-out auxiliary classes (scripts/probe_one_shot_recipe.py --trunk-features, its docstring; the
      # same runs scored both ways) ahead in every setting tried, skeleton, inertial and fused, 3 to 15
      # training classes, by 3-10 pp (7 train, skeleton: 49.1 -> 55.6; 15 train: 72.2 -> 75.7). The
      # search part keeps the thesis's embedding; scored on the trunk features its candidates give the same
      # choice (the probe's docstring: 20 epochs lead the 10 by 0.7 +- 1.2, within one SE).
      # Since then the third stage of that trunk (ResNet-18's layer3, pooled over space) in its place: ahead of
      # the whole trunk's output on held-out auxiliary classes in every setting measured (--stage-features, the
      # probe's docstring), skeleton with 3 / 7 / 11 / 15 training classes +2.3 / +1.2 / +6.5 / +2.4, fused (11)
      # +6.6, inertial (15, thigh actions held out) +8.5; with 11 skeleton classes +6.5 +- 1.8 SE over six draws.
      evaluate_on: trunk.layer3
      # Inertial images at 64 px, the modality part's size table on the third stage's features (trunk.layer3):
      # 67.6 against 66.5 at 32 px, +1.1 +- 0.8 SE over draws 0-2, past the one-SE rule that keeps the smaller
      # size. On the whole trunk's output it had measured 32 px 58.3 against 64 px 53.4, and on the embedding
      # 64 px 60.9 against 47.5. Close either way; the rule decides. The modality part's scaling table and the
      # epochs part measure at this size too.
      modality_image_size: {inertial: 64}
      # the epochs part's choice (results/default/tables/5_epochs_by_size.md, a test checks it): a run on at
      # most K auxiliary classes trains the epochs given for K (skeleton 1 epoch at 3 classes; inertial 1 at 3
      # and 3 at 11; fused the recipe's 10 throughout), every other run the recipe's 10. Measured on the third
      # stage's features (evaluate_on), which lose less to longer training than the trunk's output did: there
      # it had been skeleton 1 epoch up to 7 classes, inertial 1 at 3 and 3 up to 11, fused 3 at 3
      epochs_by_auxiliary:
        skeleton: {3: 1, 7: 10, 11: 10}
        inertial: {3: 1, 7: 10, 11: 3}
        fused: {3: 10, 7: 10, 11: 10}
    # Tables 5.3-5.5 on three seeds in every column (the skeleton column by the base's `seeds`), where one
    # had stood outside the skeleton column; and each cell's model also read at the embedding and the whole
    # trunk (table 5.3_readouts), reported, not chosen on: the cells stay evaluate_on's.
    other_seeds: [0, 1, 2]
    report_readouts: [embedding, trunk]
  # the fused scaling and the inertial images' size and scaling with the search's choice (base: modality_search*)
  # (its runs train 15 classes, past every K of epochs_by_auxiliary, which it therefore leaves empty)
  modality: {<<: *train, tables: [], modality_search: true, epochs_by_auxiliary: {}}  # 8 min
  # the chosen recipe's epochs at 3, 7 and 11 auxiliary classes (base: epochs_search_*)
  epochs: {<<: *train, tables: [], epochs_search_sizes: [3, 7, 11], epochs_by_auxiliary: {}}
  # the random class draws of every Table 5.3 cell and of Table 5.4's 6/6 rows (the base's draws), which had
  # been the skeleton column's alone inside `utd`; its table leaves the fixed rule to utd's and transfer's
  draws: {<<: *train, tables: [], draw_tables: ["5.3", "5.4"]}
  # real UTD-MHAD, inter-joint and inter-modal, three seeds and the read-out table (as utd)
  transfer: {<<: *train, tables: ["5.4", "5.5"], other_seeds: [0, 1, 2], report_readouts: [embedding, trunk]}
  # NTU-120 stand-in (every NTU table, marked synthetic, the loss ablations 5.2 and 5.9 included) + Table 5.6 status
  ntu: {<<: *train, tables: ["5.1", "5.2", "5.6", "5.7", "5.8", "5.9", "5.10"]}
