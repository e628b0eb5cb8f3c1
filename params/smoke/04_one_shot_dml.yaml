# smoke: the whole Chapter-5 pipeline in under two minutes on CPU (CI): the first row of every
# table, 2 samples per class, 32 px, one epoch, one seed, two class draws. Tests the code, not the numbers.
profile: smoke
rows_per_table: 1
seeds: [0]
draws: [0]
epochs: 1
recipes: [{name: tiny, image_size: 32, epochs: 1}]  # one candidate, so the search code runs
search_val_classes: 2
search_draws: [0]
modality_search_draws: [0]
inertial_search_sizes: [32]    # the size search's code, once
modality_image_size: {}
utd_per_class: 2
ntu_per_class: 2
epochs_search_sizes: [21]      # the epochs search's code, once (2 classes held out)
epochs_search_candidates: [1]
epochs_search_modalities: [skeleton]
evaluate_on: trunk.layer3      # the default's training parts' evaluation, so CI runs it
report_readouts: [embedding]   # the default's read-out table, so CI runs it
