# smoke: the whole Chapter-3 pipeline in a few minutes on CPU (CI): tiny images, one epoch, 2 samples
# per class and split on UTD-MHAD, 1 on every other table (synthetic stand-ins where absent, so the
# code of every table runs), one tiny recipe in the search. Tests the code, not the numbers.
profile: smoke
seeds: [0]
non_headline_seeds: null
image_size: {sparse: 32, dense: 32}
epochs: 1
utd_per_class: 2
tables: ["3.3", "3.5", "3.6", "3.7", "3.8", "3.9", "3.10"]
other_per_class: 1
other_epochs: 1
recipes:                       # one tiny candidate, so the search code runs
  - {name: "Lite0 ImageNet, 32 px", image_size: 32, epochs: 1, arch: efficientnet_lite0, weights_path: imagenet}
basic_motions_seeds: [0]
basic_motions_baselines: ["1NN-ED"]
threads: 1                     # one torch thread: beside another job, two spinning OpenMP threads took 1,395 s against 63 s alone
