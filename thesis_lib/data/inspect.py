"""``python -m thesis_lib inspect PATH``: describe one data file as a JSON object.

Recognised by extension (and, for ``.txt``, by content): NTU ``.skeleton``; UTD-MHAD ``.mat``
(skeleton or inertial); PKU-MMD skeleton ``.txt`` (150 values per line), label ``.txt``
(``label,start,end,confidence``: instance count) and split ``.txt``; UEA ``.ts``. ``label`` is
zero-based, as everywhere in ``thesis_lib``; ``trial`` is the replication/trial number. A
malformed file exits with status 2 and the :class:`DatasetFormatError` message (file, where,
what) on stderr.
"""

from __future__ import annotations

import json
import sys
from collections import Counter
from pathlib import Path

import numpy as np

from .errors import DatasetFormatError
from .sample import Sample


def configure(parser) -> None:
    parser.add_argument("path", help="a .skeleton, .mat, .txt (PKU-MMD skeleton, label or split) or .ts file")


def _sample_info(fmt: str, s: Sample) -> dict:
    info = {"format": fmt, "dataset": s.dataset, "modality": s.modality, "shape": list(s.data.shape),
            "frames": s.n_frames}
    if s.modality == "skeleton":
        m, _, v, c = s.data.shape
        present = np.any(s.data != 0, axis=(2, 3))  # person x frame
        info.update(persons=m, bodies=int(s.extra.get("n_bodies", present.any(axis=1).sum())),
                    joints=v, coords=c, layout=s.layout)
    else:
        info.update(channels=int(s.data.shape[1]), channel_names=list(s.channel_names or ()))
    info.update(label=s.label, label_name=s.label_name, subject=s.subject, setup=s.setup, camera=s.camera,
                trial=s.replication, rate_hz=s.rate_hz)
    if "video" in s.extra:
        info.update(video=s.extra["video"], view=s.extra["view"])
    return info


def _first_line(path: Path) -> str:
    from ._text import read_lines

    return next(line for line in read_lines(path) if line.strip()).strip()


def describe(path: str | Path) -> dict:
    """The JSON-able description of one data file (raises DatasetFormatError for bad files)."""
    path = Path(path)
    if not path.is_file():
        raise DatasetFormatError(path, "file", "no such file")
    suffix = path.suffix.lower()
    if suffix == ".skeleton":
        from . import ntu

        info = _sample_info("ntu_skeleton", ntu.read_skeleton(path))
    elif suffix == ".mat":
        from . import utd_mhad

        s = utd_mhad.read_file(path)
        info = _sample_info(f"utd_mhad_{s.modality}", s)
    elif suffix == ".ts":
        from .basic_motions import read_ts

        ts = read_ts(path)
        first = ts.samples[0]
        counts = Counter(s.label_name for s in ts.samples)
        info = {"format": "uea_ts", "dataset": first.dataset, "modality": first.modality, "cases": len(ts),
                "frames": first.n_frames, "channels": int(first.data.shape[1]),
                "classes": list(ts.class_names), "class_counts": {k: counts[k] for k in ts.class_names}}
    elif suffix == ".txt":
        from . import pku_mmd

        head = _first_line(path)
        if head.lower().startswith("training videos"):
            train, test = pku_mmd.read_split_file(path)
            info = {"format": "pku_mmd_split", "train_videos": len(train), "test_videos": len(test)}
        elif "," in head:
            labels = pku_mmd.read_labels(path)
            info = {"format": "pku_mmd_labels", "dataset": "pku_mmd", "video": labels.video,
                    "instances": len(labels), "classes": int(len(np.unique(labels.label))),
                    "labels": sorted({int(x) for x in labels.label}),
                    "last_frame": int(max(labels.start.max(), labels.end.max())) if len(labels) else None,
                    "confidence_counts": {int(k): int(v) for k, v in zip(*np.unique(labels.confidence,
                                                                                   return_counts=True))}}
        else:
            info = _sample_info("pku_mmd_skeleton", pku_mmd.read_skeleton(path))
    else:
        raise DatasetFormatError(path, "file name", f"unknown data format {suffix or '(no extension)'!r}; "
                                 "expected .skeleton, .mat, .txt or .ts")
    return {"path": str(path), **info}


def run(args) -> int:
    try:
        info = describe(args.path)
    except DatasetFormatError as err:
        print(f"DatasetFormatError: {err}", file=sys.stderr)
        return 2
    print(json.dumps(info))
    return 0
