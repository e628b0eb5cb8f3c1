# thesis: the protocol of §5.5.1 on a GPU: ResNet-18 (pretrained where weights_path names a local
# ImageNet resnet18 state dict; nothing is downloaded, so null trains from random init), RMSprop
# lr 1e-6, batch 32 (m = 4 per class), 100 epochs (200 for Table 5.9), embedding 128, final
# epoch; every table on its full real protocol (NTU-120 skeletons and the full Simitate tree
# required), 3 seeds everywhere, 224 px images.
profile: thesis
require_real: true
allow_synthetic: false
other_seeds: [0, 1, 2]
recipes: []                    # no search: the thesis's recipe
fused_scaling: whole_image     # §3.3.2 / §5.5.3 as printed: the fused image scaled as a whole
inertial_scaling: whole_image  # §3.3.2 as printed: the inertial image scaled as a whole
inertial_search_sizes: []      # no search
modality_image_size: {}        # every modality at the thesis's 224 px
epochs_search_sizes: []        # no search: 100 epochs on every auxiliary set, as the thesis
image_size: 224
epochs: 100
optimizer: rmsprop
lr: 1.0e-6
schedule: none
recalibrate_bn: false
ntu_scale: 1.0
ntu_per_class: null
num_workers: 8
accelerator: gpu
devices: 1
