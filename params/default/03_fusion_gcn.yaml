# default (CPU, about 2 h 10 min in two parts): the base (params/03_fusion_gcn.yaml) is this profile;
# its header gives the budget plan and the deviations from the thesis protocol. The headline part
# (6 runs of ~12 min) is the one that runs a little over an hour; `regenerate --only 03.headline`
# or `--only 03.others` reruns one part.
profile: default
parts:
  headline: {rows: ["Skeleton", "Skeleton + IMU (Center)"], probe: false}   # 3 seeds each, ~72 min
  others: {rows: ["Skeleton + IMU (Wrist/Hip)", "Skeleton + IMU (Center + Add. Edges)", "Skeleton + IMU (Wrist/Hip + Add. Edges)", "Skeleton + IMU (Channel Fusion)"]}  # 1 seed each + the probe, ~55 min
