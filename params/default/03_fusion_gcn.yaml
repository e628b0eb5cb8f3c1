# default (CPU, about 2 h in two parts of about an hour each, two torch threads): the base
# (params/03_fusion_gcn.yaml) is this profile; its header gives the budget plan and the deviations
# from the thesis protocol. `regenerate --only 03.headline` or `--only 03.others` reruns one part.
profile: default
# two threads: one part at a time on the 2-core machine, each about an hour (the per-notebook budget);
# one thread per part, two parts side by side, took 1 h 45 min each. The digits depend on the count.
threads: 2
parts:
  headline: {rows: ["Skeleton", "Skeleton + IMU (Center)"], probe: false}   # 3 seeds each, ~72 min
  others: {rows: ["Skeleton + IMU (Wrist/Hip)", "Skeleton + IMU (Center + Add. Edges)", "Skeleton + IMU (Wrist/Hip + Add. Edges)", "Skeleton + IMU (Channel Fusion)"]}  # 1 seed each + the probe, ~55 min
