# Notebook 03 (Chapter 4, Fusion-GCN, Tables 4.1-4.3): every parameter with its default, i.e. the
# `default` profile: the six Skeleton/IMU rows of Table 4.1 on the real UTD-MHAD data, cross-subject
# (odd subjects train, even test), single-stream AGCN of the thesis width (3,454,099 / 3,456,631
# parameters). Budget (CPU, params/default/03_fusion_gcn.yaml): one training run per part (3 seeds
# each for Skeleton and Skeleton + IMU (Center), 1 seed for the other four rows), the preprocessing
# probe a part of its own, and the part `table`, which pools the runs into the tables; the records
# in results/default/records/ give each part's wall time. The thesis's
# 60 epochs at T = 128 (~40 min per run even in bf16 on this CPU) do not fit, so the runs are
# shorter with the same schedule shape: T = 64, 30 epochs, three cosine cycles (warm restarts
# every 10, as 20/40 of 60), Adam 1e-3, weight decay 0.01, batch 8, bf16 autocast, final epoch.
# params/<profile>/03_fusion_gcn.yaml holds only what a profile changes.
profile: default               # the runner sets it from --profile; the override files name theirs
data_root: null                # null: --data-root, else $THESIS_DATA_ROOT, else ../shared/data
results_base: null             # null: results/<profile>/ in the repository
seed: 0                        # seeds the synthetic stand-in (the runs use `seeds`)
require_real: false            # true: absent UTD-MHAD is an error instead of a synthetic stand-in
part: null                     # the runner sets it from `parts` (default profile: one run per part, then `table`)
pool: null                     # parts whose saved runs this part pools into the tables (null: it trains `rows`)
allow_synthetic: true          # absent UTD-MHAD runs its synthetic stand-in (marked synthetic); false: an error
synthetic_scale: 0.1           # stand-in size as a fraction of UTD-MHAD's 861 records
per_class: null                # null: the full cross-subject protocol; an int caps samples per class and split
rows: ["Skeleton", "Skeleton + IMU (Center)", "Skeleton + IMU (Wrist/Hip)", "Skeleton + IMU (Center + Add. Edges)", "Skeleton + IMU (Wrist/Hip + Add. Edges)", "Skeleton + IMU (Channel Fusion)"]  # Table 4.1 rows to run
seeds: [0, 1, 2]               # seeds of the headline rows (Skeleton, Skeleton + IMU (Center)): mean and std
other_seeds: [0]               # seeds of the other four rows (budget)
# Preprocessing (thesis_lib.representations.graph_input). The thesis: IMU "resampled to be of the
# same length as the target modality T_Skl" (§4.3.1), then both "need to be adjusted to have an
# equal sequence length" (§4.3.3); either padding of the IMU satisfies that. The choice is measured:
# the probe (each training subject held out once, results/default/tables/4_preprocessing_probe.md)
# cannot tell them apart: zero padding led on one CPU (61.0 vs 58.3 %), loop padding on another
# (58.7 vs 55.2, paired +3.5 +- 2.8 SE, fold stds 21-24), so the default keeps the public code, which
# no probed setting beats by two standard errors (tested; the notebook's text and printout still
# rank by the best mean, until its next rerun).
frames: 64                     # T; the public code's 128 (longest skeleton 125) in the thesis profile
pad: loop                      # skeleton: repeat the sequence to T (public code)
imu_pad: zero                  # IMU: zeros after the recording (public code, not beaten in the probe); "loop" the alternative
# imu_scale raw (the public code, not beaten in the probe under zero padding): g and deg/s. With loop
# padding the input batch norm (one statistic per node-channel) makes any per-channel affine
# rescaling exactly irrelevant (tested); with zero padding the scale moves the padded zeros.
imu_scale: raw                 # g and deg/s, as the public code (see the comment above)
centre: true                   # 2s-AGCN pre-normalisation (public code): centre joint at the origin
rotate: true                   # ... and the body frame of the first frame
epochs: 30                     # null: the thesis's 60; an int keeps three cosine cycles (restarts at 1/3, 2/3)
restart_epochs: null           # CosineAnnealingWarmRestarts T_0; null: a third of `epochs` (thesis 20 of 60)
batch_size: 8                  # public code
lr: 0.001                      # thesis §4.4.2, Adam
weight_decay: 0.01             # public code
precision: bf16-mixed          # bf16 autocast: 11 vs 6.6 seq/s fp32 at T = 128 on this CPU; thesis fp32
selection: last                # "last": the final epoch (thesis §4.4); "val": best on held-out training subjects
val_fraction: 0.25             # training subjects held out where selection is "val" and in the probe
channels: null                 # null: the thesis's 10 AGCN blocks (64..256); a list only in smoke (narrow)
probe: true                    # the preprocessing probe on held-out training subjects (29 min, its own part in the default)
probe_frames: 64               # the probe's T
probe_epochs: 6                # the probe's epochs (one cosine cycle)
probe_folds: null              # training subjects held out in turn (null: all four); one fit per fold and setting
num_workers: 0                 # DataLoader processes; 0 on a 2-core CPU (the input is in memory)
accelerator: auto              # Lightning's Trainer(accelerator=...)
devices: auto                  # Lightning's Trainer(devices=...)
strategy: auto                 # Lightning's strategy
