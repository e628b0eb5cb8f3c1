# smoke: the whole Chapter-3 pipeline in a few minutes on CPU (CI): tiny images, one epoch,
# 2 samples per class and split on UTD-MHAD, 1 on the other tables. Tests the code, not the numbers.
profile: smoke
seed: 0
seeds: [0]
image_size: {sparse: 32, dense: 32}
epochs: 1
optimizer: adam
lr: 0.001
lr_step_epochs: 1
batch_size: 40
selection: last
recalibrate_bn: true
utd_per_class: 2
ais: true
tables: ["3.3", "3.5", "3.6", "3.7", "3.8", "3.9", "3.10"]
other_per_class: 1
other_seeds: [0]
other_epochs: 1
other_image_size: {sparse: 32, dense: 32}
num_workers: 0
