# Notebook 05 (staged; Chapter 6, Tables 6.1-6.6): every parameter with its default, i.e. the
# `default` profile (CPU, ~2 h 20 min on one idle core, in four parts of < 1 h; see the notebook intro for the
# measured estimate): every row of Tables 6.1-6.5 on the PKU-MMD cross-view protocol over the
# videos present (142 train / 70 test), one seed, final epoch. Deviations from the thesis, for the
# CPU budget: no COCO-pretrained DETR-R50 (not obtainable here): ImageNet EfficientNet-Lite0 up to
# stride 16 as backbone, a 3+3-layer transformer of width 128; a two-stage DETR (not in the
# thesis: the decoder's queries are the best encoder-token proposals, at most one per token, so
# at most 16 per 256-column window), chosen over plain DETR with query denoising on a validation
# split of the training videos (table 6_detr_variants); images
# resized to 64 rows, 2 frames per column; training on random 256-column crops (512 frames),
# inference on 50 %-overlapping windows merged by temporal NMS; few epochs; lr 2e-4 (backbone
# 2e-5) with warm-up. params/<profile>/05_detr_segmentation.yaml holds only what a profile changes.
profile: default               # the runner sets it from --profile; the override files name theirs
data_root: null                # null: --data-root, else $THESIS_DATA_ROOT, else ../shared/data
results_base: null             # null: results/<profile>/ in the repository
seed: 0                        # seeds initialisation, crops and the validation carve-out
require_real: false            # there is no synthetic stand-in: pku_mmd/ is read either way
part: null                     # the runner sets it from `parts` (default profile: two parts of < 1 h)
protocol: cross_view           # the thesis's split: train on views L and R, test on M
tables: ["6.1", "6.2", "6.3", "6.4", "6.5"]  # 6.6's rows repeat 6.3 pva and 6.4 2×pa both
rows: null                     # null: every row of `tables`; "headline": 6.3 pva and 6.4 2×pa both only; "ablation": the others
max_train_videos: null         # null: every training video present (142 of 717 for cross-view)
max_test_videos: null          # null: every test video present (70 of 359)
val_fraction: 0.2              # recordings held out of training for the probes (not used by the table rows)
height: 64                     # image rows after resizing; the thesis keeps 126-546 px
frames_per_px: 2.0             # two frames per column: 15 columns per second
backbone: lite0                # ImageNet EfficientNet-Lite0 up to stride 16 (the installed wheel's weights)
pretrained: true               # the backbone's ImageNet weights; false: from scratch
d_model: 128                   # DETR: 256; the thesis text: 512
nheads: 8                      # DETR's 8 heads
enc_layers: 3                  # DETR: 6
dec_layers: 3                  # DETR: 6
dim_feedforward: 512           # DETR: 2048
dropout: 0.1                   # DETR's dropout
num_queries: 20                # per 256-column window (~17 s, ~5 instances); the thesis: 50 per video
aux_loss: true                 # losses on every decoder layer (DETR's auxiliary decoding losses)
dn_groups: 0                   # query denoising (DN-DETR) groups in training; 0: none (two-stage has none)
two_stage: true                # queries from encoder-token proposals (models.detr); thesis: false (plain DETR)
# The model probe (notebook section "Which DETR"): each variant (DetrConfig fields) trained
# probe_epochs on the fit videos of the val_fraction split, scored on its held-out recordings.
probe_variants:                # compared in the part tables-6-1-6-2 (params/default), once
  - {name: "DETR, learned queries + query denoising (3 groups)", two_stage: false, dn_groups: 3}
  - {name: "two-stage DETR (queries from encoder proposals)", two_stage: true, dn_groups: 0}
probe_epochs: 12               # ~5 min per variant on one core
epochs: 6                      # ablation rows; the thesis: 2000
headline_epochs: 48            # 6.3 pva and 6.4 2×pa both (Table 6.6's rows); each a part of its own in params/default
crops_per_video: 4             # random crops per training video and epoch
window: 256                    # columns per crop and per inference window; null: whole videos
batch_size: 8                  # crops per step
lr: 0.0002                     # the thesis: 3e-5 (fine-tuning a COCO DETR); higher from ImageNet/scratch
lr_backbone: 0.00002           # the thesis: 1e-5
weight_decay: 0.0001           # DETR's AdamW weight decay
warmup_steps: 100              # linear warm-up, then constant (the thesis: no lr reduction)
grad_clip: 0.1                 # DETR's gradient clipping
loss_ce: 8.0                   # the thesis's class weight
loss_l1: 20.0                  # the thesis's segment (bounding-box) L1 weight
loss_giou: 20.0                # the thesis's GIoU weight
eos_coef: 0.1                  # the thesis's relative weight of the no-object class
nms_iou: 0.5                   # merging overlapping windows: per-class temporal NMS
framewise: true                # the frame-wise TCN baseline row (not in the thesis)
timeline_videos: 3             # test videos drawn in the timeline figures (Figs. 6.5/6.6)
threads: null                  # null: torch's default CPU threads
device: cpu                    # "cuda" on a GPU
cache_dir: null                # null: parsed skeletons cached under the results folder
