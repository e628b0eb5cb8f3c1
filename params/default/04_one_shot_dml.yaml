# default (CPU, 2 cores, one thread, in four parts): the base (params/04_one_shot_dml.yaml) is this
# profile; its header lists the deviations from the thesis. The search runs once; the other parts
# train with the fixed recipe of the base, which is its choice. `regenerate --only 04.utd` (or
# 04.search, 04.transfer, 04.ntu) reruns one part. Table 5.3 with its class draws is one part and
# Tables 5.4-5.5 another, so that the two run side by side, each on one core, after the search.
profile: default
threads: 1                     # one thread: measured that way, and leaves a core for a second job
parts:
  search: {tables: []}                                             # the recipe search alone, ~18 min
  utd: {tables: ["5.3"], recipes: []}                              # real UTD-MHAD, Table 5.3 + the class draws
  transfer: {tables: ["5.4", "5.5"], recipes: []}                  # real UTD-MHAD, inter-joint and inter-modal
  ntu: {tables: ["5.1", "5.6", "5.7", "5.8", "5.10"], recipes: []}  # NTU-120 stand-in + Table 5.6 status, ~10 min
