# default (CPU, 2 cores, in parts of under an hour): the base (params/02_cnn_action_recognition.yaml)
# is this profile; its header lists the deviations from the thesis protocol. The search part runs
# the recipe search, the fused-scaling ablation and BasicMotions; `regenerate --only 02.search`
# reruns it alone.
profile: default
parts:
  search: {rows: [], threads: 1}   # recipe search + fused-scaling ablation + BasicMotions, ~55 min on one thread
