# default: thesis-sized sparse images and a short speed run (laptop CPU, a few minutes)
profile: default
seed: 0
sparse_size: 224
run_benchmark: true
benchmark_samples: 10
