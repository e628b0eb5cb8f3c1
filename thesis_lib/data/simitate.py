"""Simitate readers (thesis Ch. 7, Sec. 7.3): motion-capture ``/tf`` dumps, baseline keypoint
estimates, the camera chain into the world frame, and the full dataset's folder layout.

Formats (verified on the five published basic-motion examples, see the data's SOURCE.md):

* ``<sequence>.csv`` is ``rostopic echo -p /tf``: 12 columns ``%time`` (ns), header seq,
  header stamp (ns), ``frame_id``, ``child_frame_id``, translation x y z (m), rotation x y z w.
  Rows interleave frame pairs; :func:`read_tf_csv` splits them into one timestamped
  :class:`~thesis_lib.data.sample.Sample` per (parent, child) pair, stamps from the header, in
  seconds. Leading ``/`` of tf frame names (``/kinect2_mocap``) are dropped. The file holds a
  second clock, ``%time``, when the message was recorded (``rostopic echo -b`` prints a bag's
  receive time): on the examples it runs 78-85 ms behind the hand's header stamps; it is kept as
  ``receive_stamps`` (Table 7.3's GT rows, :func:`thesis_lib.experiments.simitate.clock_table`).
* ``<sequence>.pkl`` is a Python-2 pickle ``{'baseline_trajectory': N x 4 [stamp_ns, x, y, z]}``,
  the keypoint baseline of Sec. 7.4.3 (OpenPose right wrist projected with depth) in the camera's
  optical frame. Read only through :mod:`thesis_lib.data.safe_pickle`.
* The camera chain ``world -> kinect2_mocap -> kinect2_link -> kinect2_rgb_optical_frame``:
  the motion-capture pose of the camera's rigid body, the extrinsic calibration of Sec. 7.3.3
  (rigid body to camera link) and the link-to-optical-centre transform.
  The published loader (``trajectory_loader.get_transform_to_world``) additionally appends
  ``kinect2_rgb_optical_frame -> kinect2_ir_optical_frame``; the thesis text and the issue place
  the estimates in the RGB optical frame, which is the default here (``optical_frame`` selects).
* The full dataset is laid out ``<category>/<class>/<person>/<sequence>.csv`` (or a
  ``<sequence>/`` folder holding one csv); :func:`scan_dataset` and :func:`sequence_overview`
  give Table 7.2.
"""

from __future__ import annotations

import csv
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Literal

import numpy as np

from . import safe_pickle
from .errors import DatasetFormatError
from .finite import require_finite
from .loading import LoadResult
from .sample import SIGNAL_AXES, Sample

DATASET = "simitate"
TF_HEADER = (
    "%time", "field.transforms0.header.seq", "field.transforms0.header.stamp",
    "field.transforms0.header.frame_id", "field.transforms0.child_frame_id",
    "field.transforms0.transform.translation.x", "field.transforms0.transform.translation.y",
    "field.transforms0.transform.translation.z", "field.transforms0.transform.rotation.x",
    "field.transforms0.transform.rotation.y", "field.transforms0.transform.rotation.z",
    "field.transforms0.transform.rotation.w",
)
POSE_CHANNELS = ("x", "y", "z", "qx", "qy", "qz", "qw")
POSITION_CHANNELS = ("x", "y", "z")
WORLD = "world"
HAND = "hand"
CAMERA_CHAIN = ("world", "kinect2_mocap", "kinect2_link", "kinect2_rgb_optical_frame")
IR_OPTICAL = "kinect2_ir_optical_frame"
#: The five basic motions (Table 7.2, 7.3), thesis name -> file-name prefix.
BASIC_MOTIONS = {"Circle": "circle", "Rectangle": "rect", "Triangle": "triangle", "Heart": "heart",
                 "ZickZack": "zickzack"}
_SEQ_NAME = re.compile(r"^(?P<motion>[a-z_]+?)_(?P<date>\d{4}-\d{2}-\d{2}-\d{2}-\d{2}-\d{2})$")


def _frame(name: str) -> str:
    return name.strip().lstrip("/")


def pair_key(parent: str, child: str) -> str:
    return f"{_frame(parent)}->{_frame(child)}"


# -- /tf CSV --------------------------------------------------------------------------------
def read_tf_csv(path: str | Path) -> dict[str, Sample]:
    """Every frame pair of a ``/tf`` CSV dump as a Sample, keyed ``"parent->child"``.

    Each Sample has ``data`` T x 7 (x, y, z, qx, qy, qz, qw; metres, unit quaternion in ROS
    x-y-z-w order) with ``axes=("frame", "channel")``, ``modality="mocap"`` and
    ``extra = {"stamps": seconds (T,), "stamps_ns": int64 (T,), "receive_stamps": seconds (T,),
    "receive_stamps_ns": int64 (T,), "parent", "child", "name"}`` (``receive_*``: the ``%time``
    column), rows in the order of the header stamps. Raises DatasetFormatError for a wrong header,
    a short row, non-numeric or non-finite values, or a zero quaternion.
    """
    path = Path(path)
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except (OSError, UnicodeDecodeError) as e:
        raise DatasetFormatError(path, "file", f"unreadable ({e})") from None
    if not rows:
        raise DatasetFormatError(path, "line 1", "empty file")
    header = tuple(c.strip() for c in rows[0])
    if header != TF_HEADER:
        raise DatasetFormatError(path, "line 1", f"not a /tf dump header: expected {len(TF_HEADER)} columns "
                                 f"{TF_HEADER[:3]}..., got {header[:5]}...")
    groups: dict[str, list] = {}
    for lineno, row in enumerate(rows[1:], start=2):
        if not row:
            continue
        if len(row) != len(TF_HEADER):
            raise DatasetFormatError(path, f"line {lineno}", f"{len(row)} fields, expected {len(TF_HEADER)}")
        try:
            stamp, received = int(row[2]), int(row[0])
            values = [float(v) for v in row[5:12]]
        except ValueError as e:
            raise DatasetFormatError(path, f"line {lineno}", f"non-numeric field ({e})") from None
        require_finite(path, np.asarray(values), f"line {lineno}", (TF_HEADER[5:12],))
        if np.linalg.norm(values[3:]) < 1e-9:
            raise DatasetFormatError(path, f"line {lineno}", "zero quaternion")
        groups.setdefault(pair_key(row[3], row[4]), []).append((stamp, received, values))
    if not groups:
        raise DatasetFormatError(path, "line 2", "no transforms")
    out = {}
    for key, items in groups.items():
        stamps_ns = np.array([s for s, _, _ in items], dtype=np.int64)
        order = np.argsort(stamps_ns, kind="stable")
        stamps_ns = stamps_ns[order]
        received_ns = np.array([r for _, r, _ in items], dtype=np.int64)[order]
        data = np.array([v for _, _, v in items], dtype=np.float64)[order]
        data[:, 3:] /= np.linalg.norm(data[:, 3:], axis=1, keepdims=True)
        out[key] = trajectory_sample(path, key, stamps_ns, data, receive_stamps=received_ns.astype(np.float64) / 1e9,
                                     receive_stamps_ns=received_ns)
    return out


def trajectory_sample(path, key: str, stamps_ns: np.ndarray, data: np.ndarray,
                       channels=POSE_CHANNELS, **extra) -> Sample:
    parent, child = key.split("->")
    stamps = stamps_ns.astype(np.float64) / 1e9
    duration = float(stamps[-1] - stamps[0]) if len(stamps) > 1 else 0.0
    return Sample(data=data, axes=SIGNAL_AXES, modality="mocap", dataset=DATASET,
                  rate_hz=(len(stamps) - 1) / duration if duration > 0 else None, source=str(path),
                  channel_names=tuple(channels),
                  extra={"stamps": stamps, "stamps_ns": stamps_ns, "parent": parent, "child": child,
                         "name": f"{Path(path).stem}:{key}", **extra})


def frame_pair(tf: dict[str, Sample], parent: str, child: str, path: str | Path = "<tf>") -> Sample:
    """The trajectory of one frame pair; DatasetFormatError names the pairs present if absent."""
    key = pair_key(parent, child)
    if key not in tf:
        raise DatasetFormatError(path, f"frame pair {key}", f"absent; the file has {sorted(tf)}")
    return tf[key]


def pose_matrices(sample: Sample) -> np.ndarray:
    """``(T, 4, 4)`` homogeneous transforms of a pose Sample (parent <- child)."""
    from scipy.spatial.transform import Rotation

    out = np.broadcast_to(np.eye(4), (sample.n_frames, 4, 4)).copy()
    out[:, :3, 3] = sample.data[:, :3]
    if sample.data.shape[1] == 7:
        out[:, :3, :3] = Rotation.from_quat(sample.data[:, 3:7]).as_matrix()
    return out


def static_transform(sample: Sample, at: Literal["mean", "first"] = "mean") -> np.ndarray:
    """One 4x4 transform for a frame pair that should not move (a camera on a tripod).

    ``"mean"`` averages positions and rotations (chordal L2 mean) over the recording, which
    removes motion-capture jitter; ``"first"`` takes the first pose, as the published loader does.
    """
    from scipy.spatial.transform import Rotation

    if at == "first":
        return pose_matrices(sample)[0]
    if at != "mean":
        raise ValueError(f"at must be 'mean' or 'first', not {at!r}")
    out = np.eye(4)
    out[:3, 3] = sample.data[:, :3].mean(axis=0)
    out[:3, :3] = Rotation.from_quat(sample.data[:, 3:7]).mean().as_matrix()
    return out


def camera_to_world(tf: dict[str, Sample], optical_frame: str = CAMERA_CHAIN[-1],
                    at: Literal["mean", "first"] = "mean", path: str | Path = "<tf>") -> np.ndarray:
    """``T_world<-optical`` through the camera chain ``world -> kinect2_mocap -> kinect2_link
    -> kinect2_rgb_optical_frame`` (and on to ``kinect2_ir_optical_frame`` if asked)."""
    chain = list(CAMERA_CHAIN)
    if optical_frame == IR_OPTICAL:
        chain.append(IR_OPTICAL)
    elif optical_frame != CAMERA_CHAIN[-1]:
        raise ValueError(f"optical_frame must be {CAMERA_CHAIN[-1]!r} or {IR_OPTICAL!r}")
    transform = np.eye(4)
    for parent, child in zip(chain[:-1], chain[1:]):
        transform = transform @ static_transform(frame_pair(tf, parent, child, path), at)
    return transform


# -- baseline pickles ---------------------------------------------------------------------
def read_baseline_pickle(path: str | Path, key: str = "baseline_trajectory") -> Sample:
    """The keypoint baseline estimate as a Sample: data T x 3 (x, y, z in the camera's optical
    frame, metres), ``extra["stamps"]`` in seconds, ``extra["stamps_ns"]`` as stored (float64 ns).

    Rows with non-finite positions (no depth at the keypoint, so no 3-D point) are the format's
    own gaps: they are dropped, never handed on, and counted in ``extra["rows_without_position"]``
    (the evaluation associates estimates with the ground truth by stamp, so a dropped row is an
    estimate that was not made). The five example files have none.
    """
    path = Path(path)
    obj = safe_pickle.load(path)
    if not isinstance(obj, dict) or key not in obj:
        found = sorted(map(str, obj)) if isinstance(obj, dict) else type(obj).__name__
        raise DatasetFormatError(path, f"key {key!r}", f"expected a dict holding it, found {found}")
    arr = obj[key]
    if not isinstance(arr, np.ndarray) or arr.ndim != 2 or arr.shape[1] != 4 or not np.issubdtype(arr.dtype, np.number):
        raise DatasetFormatError(path, f"key {key!r}", f"expected an N x 4 numeric array [stamp_ns, x, y, z], got "
                                 f"{getattr(arr, 'shape', type(arr).__name__)}")
    if len(arr) == 0:
        raise DatasetFormatError(path, f"key {key!r}", "empty trajectory")
    arr = arr.astype(np.float64)
    if not np.all(np.isfinite(arr[:, 0])) or np.any(np.diff(arr[:, 0]) < 0):
        raise DatasetFormatError(path, f"key {key!r}", "stamps must be finite and non-decreasing")
    has_position = np.isfinite(arr[:, 1:4]).all(axis=1)
    if not has_position.any():
        raise DatasetFormatError(path, f"key {key!r}", "no row has a finite position")
    dropped = int((~has_position).sum())
    arr = arr[has_position]
    stamps_ns = arr[:, 0]
    return Sample(data=arr[:, 1:4].copy(), axes=SIGNAL_AXES, modality="mocap", dataset=DATASET,
                  source=str(path), channel_names=POSITION_CHANNELS,
                  rate_hz=(len(arr) - 1) / ((stamps_ns[-1] - stamps_ns[0]) / 1e9) if len(arr) > 1 and stamps_ns[-1] > stamps_ns[0] else None,
                  extra={"stamps": stamps_ns / 1e9, "stamps_ns": stamps_ns, "frame": "camera_optical",
                         "name": f"{path.stem}:{key}", "rows_without_position": dropped})


def to_world(sample: Sample, camera_pose: np.ndarray) -> Sample:
    """Positions of a camera-frame Sample mapped into the world: ``p_w = T_world<-optical p_c``."""
    xyz = sample.data[:, :3] @ camera_pose[:3, :3].T + camera_pose[:3, 3]
    return sample.with_data(xyz, extra={**sample.extra, "frame": WORLD})


# -- one example sequence -----------------------------------------------------------------
@dataclass(frozen=True)
class SimitateSequence:
    """A basic-motion example: the hand ground truth and the baseline estimate, both in world."""

    name: str
    motion: str  # file-name prefix, e.g. "circle"
    hand: Sample  # world -> hand, T x 7
    estimate: Sample | None  # baseline keypoints in world, T x 3 (None without a pickle)
    camera_pose: np.ndarray  # T_world<-optical
    tf: dict[str, Sample]

    @property
    def label_name(self) -> str:
        return {v: k for k, v in BASIC_MOTIONS.items()}.get(self.motion, self.motion)


def parse_sequence_name(stem: str) -> tuple[str, str | None]:
    """``"circle_2018-08-23-17-55-04"`` -> ``("circle", "2018-08-23-17-55-04")``."""
    m = _SEQ_NAME.match(stem)
    return (m["motion"], m["date"]) if m else (stem, None)


def load_sequence(csv_path: str | Path, pkl_path: str | Path | None = None, *,
                  optical_frame: str = CAMERA_CHAIN[-1], at: Literal["mean", "first"] = "mean") -> SimitateSequence:
    """One sequence: ``world->hand`` from the CSV, the pickle beside it (``<stem>.pkl``) in world.

    Raises DatasetFormatError where the CSV has no hand frame or the camera chain is incomplete
    (only when there is an estimate to transform).
    """
    csv_path = Path(csv_path)
    tf = read_tf_csv(csv_path)
    hand = frame_pair(tf, WORLD, HAND, csv_path)
    pkl = Path(pkl_path) if pkl_path is not None else csv_path.with_suffix(".pkl")
    estimate, camera = None, None
    if pkl.exists():
        camera = camera_to_world(tf, optical_frame, at, csv_path)
        estimate = to_world(read_baseline_pickle(pkl), camera)
    elif pkl_path is not None:
        raise DatasetFormatError(pkl, "file", "not found")
    else:
        try:
            camera = camera_to_world(tf, optical_frame, at, csv_path)
        except DatasetFormatError:
            camera = None
    motion, _ = parse_sequence_name(csv_path.stem)
    return SimitateSequence(csv_path.stem, motion, hand, estimate, camera, tf)


def load_examples(folder: str | Path, *, on_error: Literal["raise", "skip"] = "raise",
                  optical_frame: str = CAMERA_CHAIN[-1]) -> LoadResult:
    """Every ``*.csv`` (with its ``.pkl``) of a folder, sorted by name, as a :class:`~.loading.LoadResult`
    of :class:`SimitateSequence` (skipped files as ``(path, message)``)."""
    if on_error not in ("raise", "skip"):
        raise ValueError("on_error must be 'raise' or 'skip'")
    out, skipped = [], []
    for path in sorted(Path(folder).glob("*.csv")):
        try:
            out.append(load_sequence(path, optical_frame=optical_frame))
        except DatasetFormatError as e:
            if on_error == "raise":
                raise
            skipped.append((e.path, str(e)))
    return LoadResult(out, skipped)


# -- the full dataset: category/class/person/sequence (Table 7.2) ---------------------------
@dataclass(frozen=True)
class SequenceRecord:
    category: str
    label: str
    person: str
    sequence: str
    csv: Path
    duration_s: float


def csv_duration(path: str | Path, child: str = HAND) -> float:
    """Duration in seconds of one frame pair's header stamps (hand by default), streamed."""
    path = Path(path)
    first = last = None
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = tuple(c.strip() for c in next(reader, ()))
        if header != TF_HEADER:
            raise DatasetFormatError(path, "line 1", "not a /tf dump header")
        for lineno, row in enumerate(reader, start=2):
            if len(row) != len(TF_HEADER):
                raise DatasetFormatError(path, f"line {lineno}", f"{len(row)} fields, expected {len(TF_HEADER)}")
            if _frame(row[4]) != child:
                continue
            try:
                stamp = int(row[2])
            except ValueError:
                raise DatasetFormatError(path, f"line {lineno}", "non-numeric stamp") from None
            first = stamp if first is None else min(first, stamp)
            last = stamp if last is None else max(last, stamp)
    if first is None:
        raise DatasetFormatError(path, f"frame {child}", "absent")
    return (last - first) / 1e9


def scan_dataset(root: str | Path, *, on_error: Literal["raise", "skip"] = "raise"
                 ) -> tuple[list[SequenceRecord], list[DatasetFormatError]]:
    """Walk ``<root>/<category>/<class>/<person>/`` for sequences: ``<sequence>.csv`` files, or
    ``<sequence>/`` folders with exactly one csv. Returns ``(records, skipped)``."""
    root = Path(root)
    if on_error not in ("raise", "skip"):
        raise ValueError("on_error must be 'raise' or 'skip'")
    records, skipped = [], []

    def fail(err: DatasetFormatError):
        if on_error == "raise":
            raise err
        skipped.append(err)

    for person_dir in sorted(p for p in root.glob("*/*/*") if p.is_dir()):
        category, label, person = person_dir.relative_to(root).parts
        for entry in sorted(person_dir.iterdir()):
            if entry.is_dir():
                csvs = sorted(entry.glob("*.csv"))
                if len(csvs) != 1:
                    fail(DatasetFormatError(entry, "sequence folder", f"expected one csv, found {len(csvs)}"))
                    continue
                csv_path, name = csvs[0], entry.name
            elif entry.suffix == ".csv":
                csv_path, name = entry, entry.stem
            else:
                continue
            try:
                records.append(SequenceRecord(category, label, person, name, csv_path, csv_duration(csv_path)))
            except DatasetFormatError as e:
                fail(e)
    return records, skipped


def sequence_overview(records: Iterable[SequenceRecord]) -> list[dict]:
    """Table 7.2: per category and class, ``# Seq``, average length in s, total length in
    minutes (the thesis's "Total Length in m": 104 circles x 6.83 s = 11.8 min), and persons."""
    groups: dict[tuple[str, str], list[SequenceRecord]] = {}
    for r in records:
        groups.setdefault((r.category, r.label), []).append(r)
    return [{"category": c, "class": k, "n_sequences": len(rs),
             "avg_length_s": float(np.mean([r.duration_s for r in rs])),
             "total_length_min": float(np.sum([r.duration_s for r in rs]) / 60.0),
             "n_persons": len({r.person for r in rs})}
            for (c, k), rs in sorted(groups.items())]
