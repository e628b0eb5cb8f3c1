# default (CPU, ~30-40 min on 2 cores): Table 3.4 on the real UTD-MHAD data (all 12 rows, full
# cross-subject protocol, 3 seeds); the other tables on small synthetic stand-ins (1 seed).
# Deviations from the thesis protocol, for the CPU budget: random init (no downloadable ImageNet
# weights), Adam lr 1e-3 instead of SGD lr 0.1 (which stays at chance level from random init in
# this budget, measured), 8 epochs with StepLR x0.1 every 4, final-epoch selection, batch-norm
# statistics recomputed on the training split before testing, 32 px sparse
# and 32 px dense images.
profile: default
seed: 0
seeds: [0, 1, 2]
image_size: {sparse: 32, dense: 32}
epochs: 8
optimizer: adam
lr: 0.001
lr_step_epochs: 4
batch_size: 40
selection: last
recalibrate_bn: true
utd_per_class: null
ais: true
tables: ["3.3", "3.5", "3.6", "3.7", "3.8", "3.9", "3.10"]
other_per_class: 2
other_seeds: [0]
other_epochs: 2
other_image_size: {sparse: 32, dense: 32}
synthetic_scale: {"3.3": 0.01, "3.5": 0.2, "3.6": 0.2, "3.7": 0.01, "3.8": 0.05, "3.9": 0.01, "3.10": 0.003}
num_workers: 0
