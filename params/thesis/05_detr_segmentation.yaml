# thesis: the protocol of §6.4.2 on a GPU, as far as it is available: 2000 epochs, lr 3e-5
# (backbone 1e-5), loss weights class 8 / L1 20 / GIoU 20, no-object 0.1, 50 queries per whole
# video (one image = one video, one column per frame), DETR's 6+6 layers of width 256. The
# COCO-pretrained DETR-R50 the thesis fine-tuned is not obtainable here: the backbone is ImageNet
# EfficientNet-Lite2 and the transformer starts from scratch. The thesis's cardinality term (0.07)
# and DICE weight (1) carry no gradient in boxes-only DETR: not used. No query denoising (not in
# the thesis), no two-stage query selection (not in the thesis). Real data required.
profile: thesis
require_real: true
height: 256
frames_per_px: 1.0
backbone: lite2
d_model: 256
enc_layers: 6
dec_layers: 6
dim_feedforward: 2048
num_queries: 50
epochs: 2000
headline_epochs: null
crops_per_video: 1
window: null
batch_size: 1
lr: 0.00003
lr_backbone: 0.00001
warmup_steps: 0
device: cuda
two_stage: false               # the thesis's DETR: learned queries
probe_variants: []             # no model probe: the thesis's model
