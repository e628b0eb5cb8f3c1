# smoke: the Chapter-6 pipeline in < 2 min on CPU (CI): 4 training and 2 test videos, Table 6.4
# only, a tiny DETR from scratch, one epoch. Tests the code, not the numbers.
profile: smoke
tables: ["6.4"]
max_train_videos: 4
max_test_videos: 2
height: 32
backbone: small
pretrained: false
d_model: 32
nheads: 4
enc_layers: 1
dec_layers: 1
dim_feedforward: 64
num_queries: 10
epochs: 1
headline_epochs: null
crops_per_video: 2
window: 128
batch_size: 4
warmup_steps: 0
timeline_videos: 2
threads: 1
probe_variants:                # the model probe's code path, one epoch per variant
  - {name: "plain", two_stage: false, dn_groups: 2}
  - {name: "two-stage", two_stage: true, dn_groups: 0}
probe_epochs: 1
