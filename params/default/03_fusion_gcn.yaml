# default (CPU): the base (params/03_fusion_gcn.yaml) is this profile; its header gives the budget
# plan and the deviations from the thesis protocol. One training run per part (12-18 min each on
# one thread where bf16 is native, two side by side; as two parts, `headline` and `others`, they took 1 h 48 and 1 h 45 min,
# over the hour a part may take), then `table`, which pools the ten runs into Table 4.1, the Table 4.3
# analogue and the confusion matrices, exactly as one run of all six rows would (each part saves its
# test predictions: notebook 03, "Pooling the parts"). `regenerate --only 03.center-s1` reruns one run,
# after which `table` is stale and runs again.
profile: default
parts:
  skeleton-s0: {rows: ["Skeleton"], seeds: [0], probe: false}
  skeleton-s1: {rows: ["Skeleton"], seeds: [1], probe: false}
  skeleton-s2: {rows: ["Skeleton"], seeds: [2], probe: false}
  center-s0: {rows: ["Skeleton + IMU (Center)"], seeds: [0], probe: false}
  center-s1: {rows: ["Skeleton + IMU (Center)"], seeds: [1], probe: false}
  center-s2: {rows: ["Skeleton + IMU (Center)"], seeds: [2], probe: false}
  wrist-hip: {rows: ["Skeleton + IMU (Wrist/Hip)"], probe: false}                           # other_seeds: 1 seed
  center-edges: {rows: ["Skeleton + IMU (Center + Add. Edges)"], probe: false}
  wrist-hip-edges: {rows: ["Skeleton + IMU (Wrist/Hip + Add. Edges)"], probe: false}
  channel-fusion: {rows: ["Skeleton + IMU (Channel Fusion)"], probe: false}
  probe: {rows: [], probe: true}   # the preprocessing probe alone (four folds, three settings)
  table:                           # the base's six rows and seeds, from the ten parts above
    probe: false
    pool: [skeleton-s0, skeleton-s1, skeleton-s2, center-s0, center-s1, center-s2, wrist-hip, center-edges,
           wrist-hip-edges, channel-fusion]
