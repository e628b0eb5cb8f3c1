# smoke: the whole Chapter-4 pipeline in under 2 min on CPU (CI): 2 samples per class and split,
# T = 16, one epoch, a narrow 3-block AGCN (smoke only), the probe included. Tests the code, not the numbers.
profile: smoke
per_class: 2
seeds: [0]
frames: 16
epochs: 1
channels: [8, 8, 16]
probe_frames: 16
probe_epochs: 1
probe_folds: 1
