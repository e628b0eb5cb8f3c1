# default (CPU, ~2 h 20 min on one idle core, in four parts of < 1 h): the base (params/05_detr_segmentation.yaml)
# is this profile; its header lists the deviations from the thesis protocol. One thread per run (the
# estimate's), so a part can run beside another job on the 2-core machine. The two headline rows
# (Table 6.6's) train 48 epochs (base `headline_epochs`), each in a part of its own: on the validation
# split of the training videos both scored higher after 48 epochs than after 24, the previous budget
# (mAP_video, scripts/probe_detr_epochs.py: 2×pa both 47.5 -> 53.8, pva 34.4 -> 41.0).
profile: default
threads: 1
parts:
  tables-6-1-6-2: {tables: ["6.1", "6.2"], framewise: false}   # the model probe + 14 representations, ~52 min
  tables-6-3-6-5: {tables: ["6.3", "6.4", "6.5"], rows: ablation, probe_variants: [], framewise: false}  # 11 representations, 6 epochs, ~35 min
  headline-pva: {tables: ["6.3"], rows: headline, probe_variants: []}  # 6.3 pva, 48 epochs, + the frame-wise baseline, ~28 min
  headline-2pa-both: {tables: ["6.4"], rows: headline, probe_variants: [], framewise: false}  # 6.4 2×pa both, 48 epochs, ~25 min
