# Every numeric table of the thesis (Memmesheimer, 2022), transcribed from
# ../shared/thesis/thesis.txt.  Read by thesis_lib.thesis.tables.load_tables();
# regenerated cells are matched against these names by thesis_lib.thesis.compare.
#
# Schema
# ------
# tables:
#   "<id>":                      # "3.4": chapter.number as in the thesis caption
#     caption: "..."             # the caption, as in the thesis
#     units: "%"                 # unit of the value columns ("%", "m", "mixed", ...)
#     column_units: {col: unit}  # optional: per-column units where they differ from `units`
#     row_header: "Approach"     # optional: header of the row-name column (default "Approach")
#     columns: [...]             # value columns; multi-level headers flattened, joined with " "
#     text_columns: [...]        # optional: non-numeric columns, given per row in `text`
#     ours_columns: [...]        # optional: where "ours" is a column, not a row (Tables 5.1, 5.8):
#                                #   a cell is the thesis's own result iff row.ours and column in ours_columns
#     rows:
#       - {name: "...", ours: true|false, values: [...], text: {col: "..."}}
#                                # values aligned with `columns`; null for '-' or an empty cell
#     notes: "..."               # optional: anything odd in the source
#
# Conventions
# -----------
# * Row names are the thesis's first column with <i>...</i> and LaTeX markup removed; citation
#   keys ([IR20]) are kept so related-work rows are unambiguous.  Footnote markers ("*": added
#   after the initial publication; the superscripts of Table 3.2) are moved out of the name into
#   the text column "Marks".  Where the first column alone is not unique (parameter sweeps,
#   grouped rows) the name joins the key columns, and the key columns stay in `text`.
# * "[%]" unit suffixes are dropped from column names (the unit is in `units`); "mAP _{action}"
#   is written "mAP_action".
# * ours: true marks the thesis's own methods (and its own dataset, Simitate); cited rows of the
#   author's earlier work that are the thesis's methods (Gimme Signals [MTP20a]) are ours too.
# * Values are the numbers as printed (percent as percent, 93.3 not 0.933).
# * Not transcribed: Table 3.1 (modality support, check marks only) and Table 7.1 (object list,
#   article numbers only): they hold no numeric results.

tables:
  "3.2":
    caption: "Action recognition datasets used in the experiments."
    units: "count"
    row_header: "Dataset"
    columns: ["Classes", "Subjects", "Setups", "Samples"]
    text_columns: ["Splits", "Modalities", "Marks"]
    rows:
      - {name: "UTD-MHAD [CJK15]", ours: false, values: [27, 8, 1, 861], text: {Splits: "Subject", Modalities: "RGB+D, Skl, IMU", Marks: "1,2"}}
      - {name: "NTU RGB+D 120 [Liu+20a]", ours: false, values: [120, 106, 32, 114480], text: {Splits: "Subject, Setup", Modalities: "RGB+D, Skl, IR", Marks: "1"}}
      - {name: "Toyota Smarthome [Das+19]", ours: false, values: [31, 18, 8, 16129], text: {Splits: "Subject, Setup", Modalities: "RGB, Skl", Marks: "*,1"}}
      - {name: "ETRI Activity [Jan+20]", ours: false, values: [55, 100, null, 112620], text: {Splits: "Subject", Modalities: "RGB+D, Skl", Marks: "*,1"}}
      - {name: "UAV-Human [Li+21]", ours: false, values: [155, 119, null, 67428], text: {Splits: "Subject", Modalities: "RGB, Skl", Marks: "*,1"}}
      - {name: "ARIL [Wan+19a]", ours: false, values: [6, null, 16, 1394], text: {Splits: "80/20", Modalities: "Wi-Fi", Marks: "1"}}
      - {name: "Simitate [Mem+19a]", ours: true, values: [27, 8, null, 1938], text: {Splits: "80/20", Modalities: "RGB+D, MoCap", Marks: "1"}}
      - {name: "Kinetics 400 [CZ17; YXL18]", ours: false, values: [400, null, null, 260000], text: {Splits: "92/8 ³", Modalities: "RGB, Skl ³", Marks: "*,1"}}
    notes: >-
      Caption shortened to its first sentence; the rest explains the marks: * experiments after
      the initial publication, 1 used for the CNN-based (Ch. 3), 2 for the GCN-based (Ch. 4)
      approaches, ³ pose features pre-calculated in [YXL18]; printed as superscripts after the
      dataset name ("UTD-MHAD ^{1,2}", "ARIL ¹") and kept in Marks. Thousands separators are
      commas ("114,480"), except Kinetics "260.000" (German separator) = 260000. Inconsistencies
      with the prose, recorded as printed: ARIL 1,394 samples here vs. "1398 CSI fingerprints"
      (1116 train / 278 test = 1394); Simitate 1,938 samples here vs. "1932 sequences containing
      27 classes" (Sec. 3.4.2) and "... 26 classes" (Sec. 5.5.2); UAV-Human 155 classes here vs. "115
      different action classes" in the prose; Toyota Smarthome 8 setups vs. "7 cameras".

  "3.3":
    caption: "Results on NTU RGB+D 120. Units are in %."
    units: "%"
    columns: ["CS", "CV"]
    text_columns: ["Marks"]
    rows:
      - {name: "Part Aware LSTM [Sha+16]", ours: false, values: [25.5, 26.3]}
      - {name: "Soft RNN [Hu+19]", ours: false, values: [36.3, 44.9]}
      - {name: "Spatio-Termoral LSTM [Liu+16a]", ours: false, values: [55.7, 57.9]}
      - {name: "GCA-LSTM et al. [Liu+17b]", ours: false, values: [58.3, 59.2]}
      - {name: "Skeleton Visualization (Single Stream) [LLC17]", ours: false, values: [60.3, 63.2]}
      - {name: "Two-Stream Attention LSTM [Liu+18b]", ours: false, values: [61.2, 63.3]}
      - {name: "Multi-Task CNN with RotClips [Ke+18]", ours: false, values: [62.2, 61.8]}
      - {name: "Body Pose Evolution Map [LY18]", ours: false, values: [64.6, 66.9]}
      - {name: "SkeleMotion [Cae+19]", ours: false, values: [67.7, 66.9]}
      - {name: "TSRJI [CBS19]", ours: false, values: [67.9, 62.8]}
      - {name: "Ours (Sparse, AIS)", ours: true, values: [70.8, 71.6]}
      - {name: "ST-GCN + AS-GCN w/DH-TCN [Pap+20]", ours: false, values: [78.3, 79.2]}
      - {name: "Ours (Dense)", ours: true, values: [80.0, 82.0], text: {Marks: "*"}}
      - {name: "4s Shift-GCN [Che+20]", ours: false, values: [85.9, 87.6], text: {Marks: "*"}}
      - {name: "Efficient-GCN-B4 [Son+21]", ours: false, values: [88.7, 89.1], text: {Marks: "*"}}
    notes: >-
      CS = cross-subject, CV = cross-view (the thesis calls NTU-120's cross-setup protocol
      cross-view here). "Spatio-Termoral" is the thesis's typo, kept. "Efficient-GCN-B4[Son+21]*"
      is printed without a space before the citation; a space is added for consistency.

  "3.4":
    caption: "Results on UTD-MHAD. Units are in %."
    units: "%"
    columns: ["Accuracy"]
    text_columns: ["Marks"]
    rows:
      - {name: "Zhao et al. [Zha+19b]", ours: false, values: [92.8]}
      - {name: "Wang et al. [Wan+18a]", ours: false, values: [85.8]}
      - {name: "Chen et al. (Kinect DMMs) [CJK15]", ours: false, values: [66.1]}
      - {name: "Chen et al. (Inertial) [CJK15]", ours: false, values: [67.2]}
      - {name: "Chen et al. (Fused) [CJK15]", ours: false, values: [79.1]}
      - {name: "Liu and Yuan [LY18]", ours: false, values: [94.5]}
      - {name: "Ours (Sparse, Skeleton)", ours: true, values: [91.1]}
      - {name: "Ours (Sparse, Skeleton, AIS)", ours: true, values: [93.3]}
      - {name: "Ours (Sparse, Inertial)", ours: true, values: [72.9]}
      - {name: "Ours (Sparse, Inertial, AIS)", ours: true, values: [81.6]}
      - {name: "Ours (Sparse, Fused)", ours: true, values: [76.1]}
      - {name: "Ours (Sparse, Fused, AIS)", ours: true, values: [86.5]}
      - {name: "Ours (Dense, Skeleton)", ours: true, values: [91.6], text: {Marks: "*"}}
      - {name: "Ours (Dense, Skeleton, AIS)", ours: true, values: [91.8], text: {Marks: "*"}}
      - {name: "Ours (Dense, Inertial)", ours: true, values: [84.9], text: {Marks: "*"}}
      - {name: "Ours (Dense, Inertial, AIS)", ours: true, values: [80.5], text: {Marks: "*"}}
      - {name: "Ours (Dense, Fused)", ours: true, values: [91.5], text: {Marks: "*"}}
      - {name: "Ours (Dense, Fused, AIS)", ours: true, values: [91.9], text: {Marks: "*"}}
    notes: >-
      One value column (Accuracy, cross-subject protocol); modality and augmentation are part of
      the row name, as in the thesis. AIS = the proposed augmentations. The summary Table 3.11
      reports different dense UTD-MHAD numbers (Skl 93.9, IMU 80.6, Fused 96.0) than this table
      (best dense 91.8 / 84.9 / 91.9); both are recorded as printed.

  "3.5":
    caption: "Results on ARIL dataset. Units are in %."
    units: "%"
    columns: ["Accuracy"]
    text_columns: ["Marks"]
    rows:
      - {name: "Wang et al. [Wan+19a]", ours: false, values: [88.1]}
      - {name: "Ours (Sparse)", ours: true, values: [91.2]}
      - {name: "Ours (Sparse, AIS)", ours: true, values: [94.9]}
      - {name: "Ours (Dense)", ours: true, values: [97.9], text: {Marks: "*"}}
      - {name: "Ours (Dense, AIS)", ours: true, values: [96.7], text: {Marks: "*"}}
    notes: "Wang et al. [Wan+19a] is the dataset authors' 1D-ResNet baseline."

  "3.6":
    caption: "Results on Simitate. Units are in %."
    units: "%"
    columns: ["Accuracy", "mpcA"]
    text_columns: ["Marks"]
    rows:
      - {name: "Ours (Sparse, Raw)", ours: true, values: [95.72, 89.15]}
      - {name: "Ours (Sparse, AIS)", ours: true, values: [96.11, 90.83]}
      - {name: "Ours (Dense, Raw)", ours: true, values: [95.96, 84.57], text: {Marks: "*"}}
      - {name: "Ours (Dense, AIS)", ours: true, values: [93.58, 85.08], text: {Marks: "*"}}
    notes: "mpcA = mean per-class accuracy; 80/20 train/test split. Ours rows are not in <i> tags here."

  "3.7":
    caption: "Action recognition results on the ETRI-Activity-3D dataset."
    units: "%"
    columns: ["Accuracy"]
    rows:
      - {name: "Beyond Joint [WW18]", ours: false, values: [79.1]}
      - {name: "SK-CNN [Cao+19]", ours: false, values: [83.6]}
      - {name: "ST-GCN [YXL18]", ours: false, values: [86.8]}
      - {name: "Motif ST-GCN [Wen+19]", ours: false, values: [89.9]}
      - {name: "Ensem-NN [Xu+18]", ours: false, values: [83.0]}
      - {name: "MANs [Liu+21a]", ours: false, values: [82.4]}
      - {name: "HCN [Li+18]", ours: false, values: [88.0]}
      - {name: "FSA-CNN [Jan+20]", ours: false, values: [90.6]}
      - {name: "Ours (dense)", ours: true, values: [90.7]}
      - {name: "Ours (dense, AIS)", ours: true, values: [91.1]}
    notes: "The table body precedes its caption in the text. Protocol: cross-subject."

  "3.8":
    caption: "Toyota Smarthome action recognition results. mpcAs are given."
    units: "%"
    columns: ["CS mpcA"]
    rows:
      - {name: "Dense Trajectories [SYS14]", ours: false, values: [41.9]}
      - {name: "LSTM [MT16]", ours: false, values: [42.5]}
      - {name: "Ours (Dense)", ours: true, values: [53.2]}
      - {name: "I3D [CZ17]", ours: false, values: [53.4]}
      - {name: "I3D [CZ17] + NL [Wan+18c]", ours: false, values: [53.6]}
      - {name: "Separable-STA [Das+19]", ours: false, values: [54.2]}
      - {name: "AssembleNet++ [Ryo+20]", ours: false, values: [63.6]}
    notes: >-
      The table body precedes its caption. "AssembleNet++[Ryo+20]" is printed without a space.
      Ours: dense representation after 150 epochs.

  "3.9":
    caption: "Action recognition results for the UAV-Human dataset."
    units: "%"
    columns: ["Accuracy (CSv1)"]
    rows:
      - {name: "DGNN [Shi+19a]", ours: false, values: [29.90]}
      - {name: "ST-GCN [YXL18]", ours: false, values: [30.25]}
      - {name: "Ours (Dense)", ours: true, values: [31.73]}
      - {name: "Ours (Dense, AIS)", ours: true, values: [33.45]}
      - {name: "Ours (Dense, 2 persons)", ours: true, values: [32.90]}
      - {name: "Ours (Dense, 2 persons, AIS)", ours: true, values: [34.40]}
      - {name: "2S-AGCN [Shi+19b]", ours: false, values: [34.84]}
      - {name: "Hard-Net [Li+20b]", ours: false, values: [36.97]}
      - {name: "Shift-GCN [Che+20]", ours: false, values: [37.98]}
    notes: "The table body precedes its caption. Dense representation after 150 epochs, CSv1 split."

  "3.10":
    caption: "Action recognition results on the Kinetics-400 dataset. Top 1 and Top 5 accuracies are given in %."
    units: "%"
    columns: ["Top 1", "Top 5"]
    rows:
      - {name: "Feature Enc. [Fer+15]", ours: false, values: [14.9, 25.8]}
      - {name: "Deep LSTM [Sha+16]", ours: false, values: [16.4, 35.3]}
      - {name: "Temporal Conv. [KR17]", ours: false, values: [20.3, 40.0]}
      - {name: "Ours (Dense)", ours: true, values: [22.7, 41.7]}
      - {name: "Ours (Dense, AIS)", ours: true, values: [24.1, 43.1]}
      - {name: "ST-GCN [YXL18]", ours: false, values: [30.7, 52.8]}
      - {name: "2s-AGCN [Shi+19b]", ours: false, values: [36.1, 58.7]}
    notes: "Pose features pre-calculated by [YXL18]; dense representation, 150 epochs."

  "3.11":
    caption: "Action recognition results on four different datasets. Accuracy in [%] is given."
    units: "%"
    column_units: {"#": "count"}
    columns: ["NTU 60 CS", "NTU 60 CV", "NTU 120 CS", "NTU 120 CV", "UTD-MHAD RGB", "UTD-MHAD Skl",
              "UTD-MHAD IMU", "UTD-MHAD Fused", "Simitate MoCap", "ARIL Wi-Fi", "#"]
    text_columns: ["Type"]
    rows:
      - {name: "Ours (Sparse)", ours: true, values: [null, null, 70.8, 71.6, null, 93.3, 81.6, 86.5, 96.1, 94.9, 4], text: {Type: "CNN"}}
      - {name: "Ours (Dense)", ours: true, values: [83.3, 81.7, 80.0, 82.0, null, 93.9, 80.6, 96.0, 96.0, 97.9, 4], text: {Type: "CNN"}}
      - {name: "Imran et al. [IR20]", ours: false, values: [null, null, null, null, 83.5, 93.5, 86.5, 97.9, null, null, 3], text: {Type: "CNN+RNN"}}
      - {name: "Ehatisham et al. [Eha+19]", ours: false, values: [null, null, null, null, 85.2, null, 91.6, 98.3, null, null, 2], text: {Type: "HOG"}}
      - {name: "Liu et al. [Liu+16a]", ours: false, values: [69.2, 77.7, 55.7, 57.9, null, null, null, null, null, null, 1], text: {Type: "LSTM"}}
      - {name: "Liu et al. [LLC17]", ours: false, values: [80.0, 87.2, 60.3, 63.2, null, null, null, null, null, null, 1], text: {Type: "CNN"}}
      - {name: "Liu et al. [Liu+20b]", ours: false, values: [91.5, 96.2, 86.9, 88.4, null, null, null, null, null, null, 1], text: {Type: "GCN"}}
      - {name: "Wang et al. [Wan+19a]", ours: false, values: [null, null, null, null, null, null, null, null, null, 89.6, 1], text: {Type: "CNN"}}
    notes: >-
      Two-level header: dataset (NTU 60, NTU 120, UTD-MHAD, Simitate, ARIL) over protocol or
      modality (CS, CV; RGB, Skl, IMU, Fused; MoCap; Wi-Fi). "#" is the number of modalities an
      approach handles (no unit). Ours (Sparse) repeats the AIS results of Tables 3.3-3.6; Ours
      (Dense) on UTD-MHAD (93.9 / 80.6 / 96.0) does not match Table 3.4 (dense best 91.8 / 84.9 /
      91.9), and its Simitate 96.0 matches Table 3.6's 95.96 rounded. NTU 60 dense numbers appear
      only here. Wang et al. [Wan+19a] on ARIL is 89.6 here but 88.1 in Table 3.5.

  "4.1":
    caption: "Comparison to the State-of-the-Art on the UTD-MHAD dataset."
    units: "%"
    columns: ["Acc"]
    rows:
      - {name: "Skeleton", ours: true, values: [92.32]}
      - {name: "RGB Patch Features R-18", ours: true, values: [27.67]}
      - {name: "RGB Encoder R-18", ours: true, values: [27.21]}
      - {name: "R(2+1)D", ours: true, values: [61.63]}
      - {name: "Skeleton + RGB Encoder R(2+1)D", ours: true, values: [91.62]}
      - {name: "Skeleton + RGB Encoder R-18", ours: true, values: [89.83]}
      - {name: "Skeleton + RGB Patch Features R-18", ours: true, values: [73.49]}
      - {name: "Skeleton + RGB Patch Features R-18 (no MLP)", ours: true, values: [44.60]}
      - {name: "Skeleton + IMU (Center)", ours: true, values: [94.42]}
      - {name: "Skeleton + IMU (Wrist/Hip)", ours: true, values: [94.07]}
      - {name: "Skeleton + IMU (Center + Add. Edges)", ours: true, values: [93.26]}
      - {name: "Skeleton + IMU (Wrist/Hip + Add. Edges)", ours: true, values: [93.26]}
      - {name: "Skeleton + IMU (Channel Fusion)", ours: true, values: [90.29]}
      - {name: "Skeleton + IMU + RGB Patch Features R-18", ours: true, values: [78.90]}
      - {name: "Skeleton + IMU + RGB Encoder R-18", ours: true, values: [92.33]}
      - {name: "Skeleton + IMU + RGB Encoder R(2+1)D", ours: true, values: [92.85]}
      - {name: "PoseMap [LY18]", ours: false, values: [94.50]}
      - {name: "Gimme Signals [MTP20a]", ours: true, values: [93.33]}
      - {name: "MCRL [LKJ19]", ours: false, values: [93.02]}
    notes: >-
      Rows without a citation are the thesis's Fusion-GCN experiments (cross-subject protocol).
      Gimme Signals [MTP20a] is the thesis's own Chapter 3 method (= Table 3.4 "Ours (Sparse,
      Skeleton, AIS)", 93.3), hence ours; it is regenerated as part of Table 3.4.

  "4.2":
    caption: "Comparison to the State-of-the-Art on the MMAct dataset."
    units: "%"
    columns: ["Acc", "F1-Measure"]
    rows:
      - {name: "Skl", ours: true, values: [87.85, 88.65]}
      - {name: "Skl+Acc(W+P)+Gyo+Ori", ours: true, values: [84.85, 85.50]}
      - {name: "Skl+Acc(W+P)+Gyo+Ori (Add. Edges)", ours: true, values: [84.40, 84.78]}
      - {name: "Skl+Acc(W)", ours: true, values: [89.32, 89.55]}
      - {name: "Skl+Acc(P)", ours: true, values: [87.70, 88.72]}
      - {name: "Skl+Gyo", ours: true, values: [86.35, 87.41]}
      - {name: "Skl+Ori", ours: true, values: [87.65, 88.64]}
      - {name: "Skl+Acc(W+P)", ours: true, values: [89.30, 89.60]}
      - {name: "SMD [HVD15] (Acc+RGB)", ours: false, values: [null, 63.89]}
      - {name: "MMD [Kon+19] (Acc+Gyo+Ori+RGB)", ours: false, values: [null, 64.33]}
      - {name: "MMAD [Kon+19] (Acc+Gyo+Ori+RGB)", ours: false, values: [null, 66.45]}
      - {name: "Multi-GAT [II21]", ours: false, values: [null, 75.24]}
      - {name: "SAKDN [Liu+21b]", ours: false, values: [null, 77.23]}
    notes: >-
      Cross-subject protocol only. Acc(W) = smartwatch accelerometer, Acc(P) = phone
      accelerometer, Gyo = gyroscope, Ori = orientation. The prose speaks of "+10.26%" and
      "+9.54%" F1 over the baseline for the all-sensor fusions (85.50 and 84.78 vs. 75.24).

  "4.3":
    caption: "Top-5 most improved classes by the fusion of skeleton (Skl) and additional accelerometer (Acc) data from the smartwatch."
    units: "%"
    row_header: "Class"
    columns: ["Skl", "Skl + Acc"]
    rows:
      - {name: "carrying_heavy", ours: true, values: [24.69, 43.83]}
      - {name: "checking_time", ours: true, values: [81.93, 96.58]}
      - {name: "drinking", ours: true, values: [85.00, 95.00]}
      - {name: "transferring_object", ours: true, values: [87.23, 96.10]}
      - {name: "pointing", ours: true, values: [84.52, 92.34]}
    notes: "MMAct per-class accuracy; the table body precedes its caption. Units not stated; per-class accuracies in %."

  "5.1":
    caption: "Results for different auxiliary training set sizes for one-shot recognition on the NTU RGB+D 120 dataset."
    units: "%"
    row_header: "#Train Classes"
    columns: ["APSR [Liu+20a]", "SL-DML (α, β = 0.5)"]
    ours_columns: ["SL-DML (α, β = 0.5)"]
    rows:
      - {name: "20", ours: true, values: [29.1, 36.7]}
      - {name: "40", ours: true, values: [34.8, 42.4]}
      - {name: "60", ours: true, values: [39.2, 49.0]}
      - {name: "80", ours: true, values: [42.8, 46.4]}
      - {name: "100", ours: true, values: [45.3, 50.9]}
    notes: >-
      Rows are the number of auxiliary (training) classes, the evaluation set is the 20 one-shot
      classes. The APSR column is related work: only the SL-DML column is the thesis's own
      (ours_columns). Header printed as "SL-DML ($\alpha, \beta = 0.5$) [%]".

  "5.2":
    caption: "Ablation study for our proposed one-shot action recognition approach on the NTU RGB+D 120 dataset."
    units: "%"
    row_header: "Miner, α, β"
    columns: ["Accuracy"]
    text_columns: ["Miner", "α", "β"]
    rows:
      - {name: "Triplet Margin [SKP15], α=1.0, β=0.0", ours: true, values: [50.6], text: {Miner: "Triplet Margin [SKP15]", "α": "1.0", "β": "0.0"}}
      - {name: "Triplet Margin [SKP15], α=0.0, β=1.0", ours: true, values: [40.4], text: {Miner: "Triplet Margin [SKP15]", "α": "0.0", "β": "1.0"}}
      - {name: "Triplet Margin [SKP15], α=0.5, β=0.5", ours: true, values: [50.5], text: {Miner: "Triplet Margin [SKP15]", "α": "0.5", "β": "0.5"}}
      - {name: "Multi Similarity [Wan+19b], α=1.0, β=0.0", ours: true, values: [52.2], text: {Miner: "Multi Similarity [Wan+19b]", "α": "1.0", "β": "0.0"}}
      - {name: "Multi Similarity [Wan+19b], α=0.0, β=1.0", ours: true, values: [40.4], text: {Miner: "Multi Similarity [Wan+19b]", "α": "0.0", "β": "1.0"}}
      - {name: "Multi Similarity [Wan+19b], α=0.5, β=0.5", ours: true, values: [50.9], text: {Miner: "Multi Similarity [Wan+19b]", "α": "0.5", "β": "0.5"}}
    notes: >-
      SL-DML with two miners and loss weights α (metric loss) and β (classification loss); the
      citations name the miners, the experiments are the thesis's. α and β are parameters, kept
      as text; the row name joins Miner, α and β.

  "5.3":
    caption: "One-shot action recognition results on the UTD-MHAD dataset."
    units: "%"
    row_header: "#Train Cl. / #Val Cl."
    columns: ["Skl.", "Inertial", "Fused"]
    text_columns: ["#Train Cl.", "#Val Cl."]
    rows:
      - {name: "23 train / 4 val", ours: true, values: [92.7, 81.3, 90.2], text: {"#Train Cl.": "23", "#Val Cl.": "4"}}
      - {name: "19 train / 8 val", ours: true, values: [74.8, 74.0, 76.0], text: {"#Train Cl.": "19", "#Val Cl.": "8"}}
      - {name: "15 train / 12 val", ours: true, values: [81.1, 63.5, 78.7], text: {"#Train Cl.": "15", "#Val Cl.": "12"}}
      - {name: "11 train / 16 val", ours: true, values: [77.7, 43.3, 69.4], text: {"#Train Cl.": "11", "#Val Cl.": "16"}}
      - {name: "7 train / 20 val", ours: true, values: [57.2, 41.3, 65.0], text: {"#Train Cl.": "7", "#Val Cl.": "20"}}
      - {name: "3 train / 24 val", ours: true, values: [59.4, 29.2, 44.7], text: {"#Train Cl.": "3", "#Val Cl.": "24"}}
    notes: >-
      SL-DML one-shot on UTD-MHAD with auxiliary classes a1..aK and evaluation classes
      a(K+1)..a27. The skeleton column header is printed "SkI. [%]" (an OCR-like "I" for "l");
      it is named "Skl." here.

  "5.4":
    caption: "Inter-joint one-shot action recognition results on the UTD-MHAD dataset."
    units: "%"
    row_header: "#Train / #Val Classes, Train Joint"
    columns: ["Accuracy"]
    text_columns: ["#Train Classes", "#Val Classes", "Train Joint"]
    rows:
      - {name: "21 train / 6 val, Left wrist", ours: true, values: [80.4], text: {"#Train Classes": "21", "#Val Classes": "6", "Train Joint": "Left wrist"}}
      - {name: "6 train / 21 val, Left leg", ours: true, values: [28.3], text: {"#Train Classes": "6", "#Val Classes": "21", "Train Joint": "Left leg"}}
      - {name: "6 train / 6 val, Left wrist", ours: true, values: [18.8], text: {"#Train Classes": "6", "#Val Classes": "6", "Train Joint": "Left wrist"}}
      - {name: "6 train / 6 val, Left leg", ours: true, values: [59.7], text: {"#Train Classes": "6", "#Val Classes": "6", "Train Joint": "Left leg"}}
    notes: >-
      Inertial data; the IMU is worn on the wrist (actions a1-a21) or the leg (a22-a27). "Train
      Joint" is where the IMU was worn for the auxiliary classes; "Left wrist" / "Left leg" as
      printed.

  "5.5":
    caption: "Inter-modal one-shot action recognition results on the UTD-MHAD dataset."
    units: "%"
    row_header: "Train -> Val. Modality (Representation)"
    columns: ["Accuracy"]
    text_columns: ["Train Modality", "Val. Modality", "Representation"]
    rows:
      - {name: "Skeleton -> Inertial (Sparse)", ours: true, values: [35.5], text: {"Train Modality": "Skeleton", "Val. Modality": "Inertial", Representation: "Sparse"}}
      - {name: "Inertial -> Skeleton (Sparse)", ours: true, values: [40.5], text: {"Train Modality": "Inertial", "Val. Modality": "Skeleton", Representation: "Sparse"}}
      - {name: "Skeleton -> Inertial (Dense)", ours: true, values: [23.1], text: {"Train Modality": "Skeleton", "Val. Modality": "Inertial", Representation: "Dense"}}
      - {name: "Inertial -> Skeleton (Dense)", ours: true, values: [40.5], text: {"Train Modality": "Inertial", "Val. Modality": "Skeleton", Representation: "Dense"}}
    notes: >-
      The prose gives "+17.4%" for inertial->skeleton over the reverse direction: that is the
      dense pair (40.5 - 23.1); the sparse pair differs by 5.0. Both inertial->skeleton rows are 40.5.

  "5.6":
    caption: "One-shot action recognition results on the Simitate dataset."
    units: "%"
    row_header: "#Train / #Val Classes"
    columns: ["Accuracy"]
    text_columns: ["#Train Classes", "#Val Classes"]
    rows:
      - {name: "22 train / 4 val", ours: true, values: [100.0], text: {"#Train Classes": "22", "#Val Classes": "4"}}
      - {name: "18 train / 4 val", ours: true, values: [98.8], text: {"#Train Classes": "18", "#Val Classes": "4"}}
      - {name: "14 train / 4 val", ours: true, values: [99.4], text: {"#Train Classes": "14", "#Val Classes": "4"}}
      - {name: "10 train / 4 val", ours: true, values: [93.1], text: {"#Train Classes": "10", "#Val Classes": "4"}}
      - {name: "18 train / 8 val", ours: true, values: [76.7], text: {"#Train Classes": "18", "#Val Classes": "8"}}
      - {name: "14 train / 12 val", ours: true, values: [61.2], text: {"#Train Classes": "14", "#Val Classes": "12"}}
      - {name: "10 train / 16 val", ours: true, values: [56.6], text: {"#Train Classes": "10", "#Val Classes": "16"}}
    notes: "SL-DML on Simitate motion-capture data (26 classes in Ch. 5); the first four rows use a static evaluation set of 4 classes."

  "5.7":
    caption: "One-shot action recognition results on the NTU RGB+D 120 dataset."
    units: "%"
    columns: ["Accuracy"]
    rows:
      - {name: "Attention Network [Liu+17b]", ours: false, values: [41.0]}
      - {name: "Fully Connected [Liu+17b]", ours: false, values: [42.1]}
      - {name: "Average Pooling [Liu+18b]", ours: false, values: [42.9]}
      - {name: "APSR [Liu+20a]", ours: false, values: [45.3]}
      - {name: "TCN [Sab+21]", ours: false, values: [46.5]}
      - {name: "SL-DML (ours)", ours: true, values: [50.9]}
      - {name: "Skeleton-DML (ours)", ours: true, values: [54.2]}
    notes: "Caption printed with *NTU RGB+D 120* in emphasis; markup removed."

  "5.8":
    caption: "Results for different auxiliary training set sizes for one-shot recognition on the NTU RGB+D 120 dataset in %."
    units: "%"
    row_header: "#Train Classes"
    columns: ["APSR [Liu+20a]", "SL-DML", "Skeleton-DML"]
    ours_columns: ["SL-DML", "Skeleton-DML"]
    rows:
      - {name: "20", ours: true, values: [29.1, 36.7, 28.6]}
      - {name: "40", ours: true, values: [34.8, 42.4, 37.5]}
      - {name: "60", ours: true, values: [39.2, 49.0, 48.6]}
      - {name: "80", ours: true, values: [42.8, 46.4, 48.0]}
      - {name: "100", ours: true, values: [45.3, 50.9, 54.2]}
    notes: "The APSR and SL-DML columns repeat Table 5.1. Only SL-DML and Skeleton-DML are the thesis's own (ours_columns)."

  "5.9":
    caption: "Ablation study for our proposed one-shot action recognition with different representations, embedding sizes, losses and augmentations. Results are given for a training over 200 epochs. Units are in %."
    units: "%"
    row_header: "Representation (Transform, Loss)"
    columns: ["128", "256", "512"]
    text_columns: ["Representation", "Transform", "Loss"]
    rows:
      - {name: "SL-DML (None, MS)", ours: true, values: [55.2, 50.6, 52.7], text: {Representation: "SL-DML", Transform: "None", Loss: "MS"}}
      - {name: "SL-DML (None, TM)", ours: true, values: [51.5, 51.7, 54.0], text: {Representation: "SL-DML", Transform: "None", Loss: "TM"}}
      - {name: "SL-DML (Rot, MS)", ours: true, values: [51.8, 55.3, 55.8], text: {Representation: "SL-DML", Transform: "Rot", Loss: "MS"}}
      - {name: "SL-DML (Rot, TM)", ours: true, values: [53.6, 54.8, 55.5], text: {Representation: "SL-DML", Transform: "Rot", Loss: "TM"}}
      - {name: "Skeleton-DML (None, MS)", ours: true, values: [54.7, 51.5, 53.1], text: {Representation: "Skeleton-DML", Transform: "None", Loss: "MS"}}
      - {name: "Skeleton-DML (None, TM)", ours: true, values: [47.5, 51.9, 54.0], text: {Representation: "Skeleton-DML", Transform: "None", Loss: "TM"}}
      - {name: "Skeleton-DML (Rot, MS)", ours: true, values: [55.3, 58.0, 58.6], text: {Representation: "Skeleton-DML", Transform: "Rot", Loss: "MS"}}
      - {name: "Skeleton-DML (Rot, TM)", ours: true, values: [56.0, 55.1, 56.1], text: {Representation: "Skeleton-DML", Transform: "Rot", Loss: "TM"}}
    notes: >-
      Value columns are embedding sizes (128, 256, 512). Transform: None or Rot (random rotations
      of 5 degrees); Loss: MS = Multi-Similarity, TM = Triplet Margin. The prose highlights 55.2
      (best without augmentation), 56.0, 58.0 and 56.1.

  "5.10":
    caption: "Ablation study for different representations."
    units: "%"
    row_header: "Representation"
    columns: ["Accuracy"]
    rows:
      - {name: "Skepxel [LAM19]", ours: false, values: [29.6]}
      - {name: "SkeleMotion Orientation [Cae+19]", ours: false, values: [34.4]}
      - {name: "SkeleMotion MagnitudeOrientation [Cae+19]", ours: false, values: [39.2]}
      - {name: "TSSI [Yan+19]", ours: false, values: [41.0]}
      - {name: "Gimme Signals [MTP20a]", ours: true, values: [41.5]}
      - {name: "SkeleMotion Magnitude [Cae+19]", ours: false, values: [44.4]}
      - {name: "SL-DML", ours: true, values: [50.9]}
      - {name: "Skeleton-DML", ours: true, values: [54.2]}
    notes: >-
      NTU RGB+D 120 one-shot. Every row was trained by the thesis in its own metric-learning
      pipeline (ResNet-18, Section 5.5.3); only the representation differs, so all rows are
      regenerable. ours marks the thesis's own representations (Gimme Signals [MTP20a], SL-DML,
      Skeleton-DML); the others are related representations re-implemented for this table.

  "6.1":
    caption: "Results for dense representations using different coordinate encoding methods."
    units: "%"
    row_header: "Encoding"
    columns: ["mAP_action", "mAP_video"]
    rows:
      - {name: "RGB", ours: true, values: [12.4, 13.0]}
      - {name: "grayC", ours: true, values: [45.1, 46.1]}
      - {name: "grayJ", ours: true, values: [28.7, 29.5]}
      - {name: "3×RGB", ours: true, values: [44.6, 45.0]}
    notes: "PKU-MMD cross-view split; mean average precision in % per action class (mAP_action) and per video (mAP_video)."

  "6.2":
    caption: "Results with the standard Kinect v2 and the TSSI joint orders and varying normalization methods."
    units: "%"
    row_header: "Joint order, Normalization"
    columns: ["3×RGB mAP_action", "3×RGB mAP_video", "grayC mAP_action", "grayC mAP_video"]
    text_columns: ["Joint order", "Normalization"]
    rows:
      - {name: "Kinect v2, raw values", ours: true, values: [44.6, 45.0, 45.1, 46.1], text: {"Joint order": "Kinect v2", Normalization: "raw values"}}
      - {name: "Kinect v2, nP", ours: true, values: [45.4, 46.0, 42.1, 41.7], text: {"Joint order": "Kinect v2", Normalization: "nP"}}
      - {name: "Kinect v2, nPM", ours: true, values: [39.0, 40.4, 47.6, 48.7], text: {"Joint order": "Kinect v2", Normalization: "nPM"}}
      - {name: "Kinect v2, nRM", ours: true, values: [40.4, 40.6, 49.7, 51.8], text: {"Joint order": "Kinect v2", Normalization: "nRM"}}
      - {name: "TSSI, nP", ours: true, values: [53.2, 54.6, 44.6, 46.4], text: {"Joint order": "TSSI", Normalization: "nP"}}
      - {name: "TSSI, nRM", ours: true, values: [56.3, 58.0, 51.3, 52.4], text: {"Joint order": "TSSI", Normalization: "nRM"}}
    notes: >-
      Two-level header (encoding 3×RGB / grayC over mAP_action / mAP_video); group rows "Kinect v2"
      and "TSSI" (joint order) precede their normalizations, so row names join both. TSSI has no
      "raw values" or nPM row. The Kinect v2 raw-values row equals Table 6.1's 3×RGB and grayC rows.

  "6.3":
    caption: "Ablation study modal features. Positional data (p) as before with versions using joint velocities (v), joint angles (a) and angular velocities (A) as well as stacks of these features."
    units: "%"
    column_units: {height: "px"}
    row_header: "Feature"
    columns: ["height", "nRM TSSI 3×RGB mAP_action", "nRM TSSI 3×RGB mAP_video"]
    rows:
      - {name: "p", ours: true, values: [147, 56.3, 58.0]}
      - {name: "v", ours: true, values: [147, 22.9, 21.6]}
      - {name: "a", ours: true, values: [126, 43.0, 43.5]}
      - {name: "A", ours: true, values: [126, 9.7, 10.1]}
      - {name: "pv", ours: true, values: [294, 67.2, 68.1]}
      - {name: "pva", ours: true, values: [420, 76.2, 77.0]}
      - {name: "pvaA", ours: true, values: [546, 70.2, 71.4]}
    notes: >-
      height is the representation image height in pixels (printed "147px"), a property of the
      representation, not a trained result (147 = 49 TSSI joint entries × 3 for 3×RGB; 126 = 42
      angles × 3; stacks add up: pv 294, pva 420, pvaA 546). All rows use nRM normalisation, TSSI joint order and 3×RGB encoding (the header's
      upper level). The p row repeats Table 6.2 "TSSI, nRM".

  "6.4":
    caption: "Results with two skeletons"
    units: "%"
    columns: ["mAP_action", "mAP_video"]
    rows:
      - {name: "4×pa", ours: true, values: [71.7, 72.0]}
      - {name: "2×pa both", ours: true, values: [77.9, 79.0]}
      - {name: "hybrid", ours: true, values: [73.6, 74.7]}
    notes: "Row names printed in LaTeX ($4\\times pa$). 4×pa equals Table 6.5 \"TSSI 4×RGB pa\" (364 px tall)."

  "6.5":
    caption: "Comparison of dense- and sparse representations."
    units: "%"
    column_units: {height: "px"}
    columns: ["height", "mAP_action", "mAP_video"]
    rows:
      - {name: "sparse p", ours: true, values: [420, 59.3, 59.2]}
      - {name: "sparse pa", ours: true, values: [420, 58.7, 59.4]}
      - {name: "TSSI 6×RGB p", ours: true, values: [294, 68.0, 69.5]}
      - {name: "TSSI 4×RGB pa", ours: true, values: [364, 71.7, 72.0]}
    notes: "height in pixels (printed \"420px\"). sparse = the Chapter 3 sparse signal image."

  "6.6":
    caption: "Comparison with related approaches."
    units: "%"
    columns: ["mAP @ ω = 0.5"]
    rows:
      - {name: "Li et al. [Li+19b]", ours: false, values: [94.4]}
      - {name: "Li et al. [Li+17]", ours: false, values: [93.7]}
      - {name: "JCRRNN [Li+16]", ours: false, values: [53.3]}
      - {name: "nRM TSSI 3×RGB pva (ours)", ours: true, values: [77.0]}
      - {name: "nRM TSSI 2×RGB pa both (ours)", ours: true, values: [79.0]}
    notes: >-
      mAP at overlap threshold ω = 0.5 (header printed "mAP @ $\omega = 0.5$"). Our two rows are
      the mAP_video values of Table 6.3 (pva, 77.0) and Table 6.4 (2×pa both, 79.0), though Table
      6.4 names it "2×pa both" and here it is "2×RGB pa both".

  "7.2":
    caption: "Sequence overview"
    units: "mixed"
    column_units: {"# Seq": "count", "Avg. Length in s": "s", "Total Length in m": "min"}
    row_header: "Sequence"
    columns: ["# Seq", "Avg. Length in s", "Total Length in m"]
    text_columns: ["Category"]
    rows:
      - {name: "Circle", ours: true, values: [104, 6.83, 11.58], text: {Category: "Basic Motions"}}
      - {name: "Rectangle", ours: true, values: [105, 6.84, 11.97], text: {Category: "Basic Motions"}}
      - {name: "Heart", ours: true, values: [85, 6.85, 9.70], text: {Category: "Basic Motions"}}
      - {name: "Triangle", ours: true, values: [85, 6.85, 9.70], text: {Category: "Basic Motions"}}
      - {name: "Zickzack", ours: true, values: [85, 6.83, 9.68], text: {Category: "Basic Motions"}}
      - {name: "Reach", ours: true, values: [79, 7.97, 10.49], text: {Category: "Motion"}}
      - {name: "Move", ours: true, values: [79, 7.96, 10.48], text: {Category: "Motion"}}
      - {name: "Push", ours: true, values: [30, 9.40, 4.70], text: {Category: "Motion"}}
      - {name: "Pick", ours: true, values: [79, 7.97, 10.49], text: {Category: "Motion"}}
      - {name: "Place", ours: true, values: [79, 7.96, 10.49], text: {Category: "Motion"}}
      - {name: "Pour", ours: true, values: [224, 8.25, 30.83], text: {Category: "Motion"}}
      - {name: "Stack", ours: true, values: [63, 14.63, 15.36], text: {Category: "Motion"}}
      - {name: "Wipe", ours: true, values: [31, 29.06, 15.01], text: {Category: "Motion"}}
      - {name: "Mix", ours: true, values: [33, 14.36, 7.90], text: {Category: "Motion"}}
      - {name: "Ironing", ours: true, values: [92, 31.74, 48.66], text: {Category: "Complex"}}
      - {name: "Clean", ours: true, values: [92, 28.11, 43.11], text: {Category: "Complex"}}
      - {name: "Throw", ours: true, values: [50, 6.84, 5.70], text: {Category: "Complex"}}
      - {name: "Cut", ours: true, values: [49, 19.37, 15.82], text: {Category: "Complex"}}
      - {name: "Open", ours: true, values: [40, 9.37, 6.24], text: {Category: "Complex"}}
      - {name: "Close", ours: true, values: [20, 4.34, 1.44], text: {Category: "Complex"}}
      - {name: "Rearrange", ours: true, values: [65, 19.33, 20.94], text: {Category: "Sequential"}}
      - {name: "Pick and Place", ours: true, values: [409, 14.21, 96.91], text: {Category: "Sequential"}}
      - {name: "Place into", ours: true, values: [60, 10.67, 10.67], text: {Category: "Sequential"}}
      - {name: "Bring", ours: true, values: [82, 21.02, 28.73], text: {Category: "Sequential"}}
    notes: >-
      Simitate, the thesis's own dataset (hence ours). Group rows (Basic Motions, Motion,
      Complex, Sequential) are kept in the text column Category. "Total Length in m" is in
      minutes, not metres: # Seq × Avg. Length / 60 reproduces it to 0.05 (105 × 6.84 s / 60 = 11.97;
      85 × 6.85 / 60 = 9.70), except Circle: 104 × 6.83 / 60 = 11.84, printed 11.58. Heart and
      Triangle have identical rows. The # Seq column sums to 2,120.

  "7.3":
    caption: "Evaluation of the absolute translation error (units are in m)"
    units: "m"
    row_header: "Sequence, Robot, Hand source"
    columns: ["Min", "Max", "Mean", "RMSE"]
    text_columns: ["Sequence", "Robot", "Hand source"]
    rows:
      - {name: "Circle, TIAGo KP", ours: true, values: [0.006, 0.673, 0.105, 0.160], text: {Sequence: "Circle", Robot: "TIAGo", "Hand source": "KP"}}
      - {name: "Circle, TIAGo GT", ours: true, values: [0.007, 0.108, 0.034, 0.038], text: {Sequence: "Circle", Robot: "TIAGo", "Hand source": "GT"}}
      - {name: "Circle, Sawyer KP", ours: true, values: [0.011, 0.755, 0.110, 0.174], text: {Sequence: "Circle", Robot: "Sawyer", "Hand source": "KP"}}
      - {name: "Circle, Sawyer GT", ours: true, values: [0.003, 0.333, 0.030, 0.041], text: {Sequence: "Circle", Robot: "Sawyer", "Hand source": "GT"}}
      - {name: "Rectangle, TIAGo KP", ours: true, values: [0.010, 0.548, 0.065, 0.086], text: {Sequence: "Rectangle", Robot: "TIAGo", "Hand source": "KP"}}
      - {name: "Rectangle, TIAGo GT", ours: true, values: [0.005, 0.139, 0.028, 0.032], text: {Sequence: "Rectangle", Robot: "TIAGo", "Hand source": "GT"}}
      - {name: "Rectangle, Sawyer KP", ours: true, values: [0.009, 0.769, 0.061, 0.086], text: {Sequence: "Rectangle", Robot: "Sawyer", "Hand source": "KP"}}
      - {name: "Rectangle, Sawyer GT", ours: true, values: [0.005, 0.386, 0.026, 0.033], text: {Sequence: "Rectangle", Robot: "Sawyer", "Hand source": "GT"}}
      - {name: "Triangle, TIAGo KP", ours: true, values: [0.015, 0.382, 0.068, 0.094], text: {Sequence: "Triangle", Robot: "TIAGo", "Hand source": "KP"}}
      - {name: "Triangle, TIAGo GT", ours: true, values: [0.007, 0.112, 0.024, 0.034], text: {Sequence: "Triangle", Robot: "TIAGo", "Hand source": "GT"}}
      - {name: "Triangle, Sawyer KP", ours: true, values: [0.014, 0.400, 0.078, 0.106], text: {Sequence: "Triangle", Robot: "Sawyer", "Hand source": "KP"}}
      - {name: "Triangle, Sawyer GT", ours: true, values: [0.007, 0.114, 0.025, 0.036], text: {Sequence: "Triangle", Robot: "Sawyer", "Hand source": "GT"}}
      - {name: "Heart, TIAGo KP", ours: true, values: [0.011, 0.362, 0.054, 0.073], text: {Sequence: "Heart", Robot: "TIAGo", "Hand source": "KP"}}
      - {name: "Heart, TIAGo GT", ours: true, values: [0.007, 0.083, 0.027, 0.033], text: {Sequence: "Heart", Robot: "TIAGo", "Hand source": "GT"}}
      - {name: "Heart, Sawyer KP", ours: true, values: [0.010, 0.701, 0.057, 0.085], text: {Sequence: "Heart", Robot: "Sawyer", "Hand source": "KP"}}
      - {name: "Heart, Sawyer GT", ours: true, values: [0.005, 0.184, 0.030, 0.037], text: {Sequence: "Heart", Robot: "Sawyer", "Hand source": "GT"}}
      - {name: "ZickZack, TIAGo KP", ours: true, values: [0.024, 0.213, 0.072, 0.081], text: {Sequence: "ZickZack", Robot: "TIAGo", "Hand source": "KP"}}
      - {name: "ZickZack, TIAGo GT", ours: true, values: [0.001, 0.098, 0.036, 0.043], text: {Sequence: "ZickZack", Robot: "TIAGo", "Hand source": "GT"}}
      - {name: "ZickZack, Sawyer KP", ours: true, values: [0.022, 0.214, 0.070, 0.079], text: {Sequence: "ZickZack", Robot: "Sawyer", "Hand source": "KP"}}
      - {name: "ZickZack, Sawyer GT", ours: true, values: [0.002, 0.108, 0.035, 0.043], text: {Sequence: "ZickZack", Robot: "Sawyer", "Hand source": "GT"}}
    notes: >-
      Absolute trajectory (translation) error of the first sequence of each basic-motion set,
      imitated by two simulated robots from estimated hand keypoints (KP) or the ground-truth hand
      position (GT). Group rows (the sequence) precede four robot rows, so names join both. The
      sequence is spelled "ZickZack" here and "Zickzack" in Table 7.2.
