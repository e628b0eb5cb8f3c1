# thesis: the protocol of §3.3.7 on a GPU, on the real datasets only: EfficientNet-B2, SGD lr 0.1
# momentum 0.9, StepLR x0.1 every 30 epochs, batch 40, >= 150 epochs with early stopping (patience 30)
# and checkpoint on validation accuracy (validation = 25 % of the training subjects, never the test
# split), 16-mixed precision, gradient clipping 0.5; every table on its full protocol, 3 seeds.
# Set weights_path to a local ImageNet efficientnet_b2 state dict to fine-tune as the thesis did
# (null: random init; nothing is downloaded). No recipe search: the thesis's recipe.
profile: thesis
require_real: true
allow_synthetic: false
non_headline_seeds: null
image_size: {sparse: 224, dense: 224}
epochs: null
optimizer: sgd
lr: 0.1
schedule: step
weight_decay: 0.0
arch: efficientnet_b2
batch_size: 40
selection: val
recalibrate_bn: false
tables: ["3.3", "3.5", "3.6", "3.7", "3.8", "3.9", "3.10"]
other_per_class: null
other_seeds: [0, 1, 2]
other_epochs: null
other_image_size: {sparse: 224, dense: 224}
synthetic_scale: {"3.3": 1.0, "3.5": 1.0, "3.6": 1.0, "3.7": 1.0, "3.8": 1.0, "3.9": 1.0, "3.10": 1.0}
num_workers: 8
accelerator: gpu
devices: 1
weights_path: null
recipes: []
fused_scaling: whole_image     # §3.3.2 as printed: the fused image scaled as a whole
fused_ablation_seeds: []
basic_motions: false           # not a thesis table (the default profile's extra)
