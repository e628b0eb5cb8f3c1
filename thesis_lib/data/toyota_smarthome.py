"""Toyota Smarthome (trimmed) skeletons (Das et al. 2019, ICCV; thesis §3.4.2, Table 3.8).

Published format (project page, "Toyota Smarthome skeleton v1.2", LCR-Net++ poses): one JSON
file per video clip ``<Activity>_p<subject>_r<take>_v<view>_c<camera>_pose3d.json``::

    {"njts": 13,
     "frames": [[{"pose2d": [x_1..x_13, y_1..y_13], "pose3d": [x_1..x_13, y_1..y_13, z_1..z_13],
                  "cumscore": s}, ...],      # the detections of frame 1
                ...]}

i.e. per frame a list of detected people, each with its 2-D and 3-D pose stored axis-major
(all x, then all y, then all z), as LCR-Net writes them. The reader keeps the 3-D poses of up to
``max_persons`` people per frame, best ``cumscore`` first; frames without detections stay zero.

Protocol cross-subject (Das et al. 2019): subjects 3, 4, 6, 7, 9, 12, 13, 15, 17, 19, 25 train,
the other 7 test; the metric is the mean per-class accuracy (classes are very imbalanced).
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np

from .errors import DatasetFormatError
from .loading import LoadResult, load_folder
from .sample import SKELETON_AXES, Sample

DATASET = "toyota_smarthome"
N_JOINTS = 13
ACTIVITIES = (
    "Cook.Cleandishes", "Cook.Cleanup", "Cook.Cut", "Cook.Stir", "Cook.Usestove", "Cutbread", "Drink.Frombottle",
    "Drink.Fromcan", "Drink.Fromcup", "Drink.Fromglass", "Eat.Attable", "Eat.Snack", "Enter", "Getup", "Laydown",
    "Leave", "Makecoffee.Pourgrains", "Makecoffee.Pourwater", "Maketea.Boilwater", "Maketea.Insertteabag",
    "Pour.Frombottle", "Pour.Fromcan", "Pour.Fromkettle", "Readbook", "Sitdown", "Takepills", "Uselaptop",
    "Usetablet", "Usetelephone", "Walk", "WatchTV")
CROSS_SUBJECT_TRAIN = (3, 4, 6, 7, 9, 12, 13, 15, 17, 19, 25)
NAME_RE = re.compile(r"^(?P<activity>[A-Za-z.]+)_p(?P<subject>\d+)_r(?P<take>\d+)_v(?P<view>\d+)_c(?P<camera>\d+)")


def parse_name(name: str) -> dict:
    m = NAME_RE.match(name)
    if not m:
        raise ValueError(f"not a Toyota Smarthome clip name: {name!r}")
    act = m["activity"]
    return {"label": ACTIVITIES.index(act) if act in ACTIVITIES else None, "label_name": act,
            "subject": int(m["subject"]), "replication": int(m["take"]), "setup": int(m["view"]),
            "camera": int(m["camera"])}


def read_pose_json(path: str | Path, max_persons: int = 1) -> Sample:
    """One clip as an ``M x T x 13 x 3`` skeleton Sample of LCR-Net 3-D poses."""
    path = Path(path)
    try:
        obj = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
        raise DatasetFormatError(path, "file", f"not readable JSON ({e})") from None
    if not isinstance(obj, dict) or not isinstance(obj.get("frames"), list):
        raise DatasetFormatError(path, "top level", "expected {'njts': 13, 'frames': [...]}")
    njts = int(obj.get("njts", N_JOINTS))
    frames = obj["frames"]
    if not frames:
        raise DatasetFormatError(path, "frames", "no frames")
    data = np.zeros((max_persons, len(frames), njts, 3), dtype=np.float32)
    for t, people in enumerate(frames):
        if not isinstance(people, list):
            raise DatasetFormatError(path, f"frames[{t}]", "expected a list of detections")
        people = sorted(people, key=lambda p: -float(p.get("cumscore", 0.0)))[:max_persons]
        for m, person in enumerate(people):
            pose = person.get("pose3d")
            if pose is None or len(pose) != 3 * njts:
                raise DatasetFormatError(path, f"frames[{t}][{m}].pose3d", f"expected {3 * njts} values")
            data[m, t] = np.asarray(pose, dtype=np.float32).reshape(3, njts).T  # axis-major -> joint x xyz
    try:
        meta = parse_name(path.name)
    except ValueError:
        meta = {}
    return Sample(data, SKELETON_AXES, "skeleton", label=meta.get("label"), label_name=meta.get("label_name"),
                  dataset=DATASET, subject=meta.get("subject"), setup=meta.get("setup"), camera=meta.get("camera"),
                  replication=meta.get("replication"), source=str(path),
                  extra={"name": path.name.split("_pose3d")[0], "joints": "lcrnet13"})


def load_toyota_smarthome(folder: str | Path, on_error: str = "raise", progress: bool = False) -> LoadResult:
    return load_folder(folder, read_pose_json, pattern="*_pose3d.json", on_error=on_error, progress=progress)


def is_cross_subject_train(subject: int) -> bool:
    return subject in CROSS_SUBJECT_TRAIN


__all__ = ["ACTIVITIES", "CROSS_SUBJECT_TRAIN", "parse_name", "read_pose_json", "load_toyota_smarthome",
           "is_cross_subject_train"]
