# default (CPU, ~1 h 50 min on one idle core, in two parts of < 1 h): the base (params/05_detr_segmentation.yaml)
# is this profile; its header lists the deviations from the thesis protocol. One thread per run (the
# estimate's), so a part can run beside another job on the 2-core machine.
profile: default
threads: 1
parts:
  tables-6-1-6-2: {tables: ["6.1", "6.2"], framewise: false}   # the model probe + 14 representations, ~52 min
  tables-6-3-6-5: {tables: ["6.3", "6.4", "6.5"], probe_variants: []}  # 13 + the frame-wise baseline, ~55 min
