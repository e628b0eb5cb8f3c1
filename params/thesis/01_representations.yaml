# thesis: the public code's 500 x 500 sparse images; speed run with more inputs
profile: thesis
seed: 0
sparse_size: 500
run_benchmark: true
benchmark_samples: 50
