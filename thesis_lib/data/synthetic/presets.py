"""Named SYNTHETIC stand-ins mirroring the structure of the thesis's datasets (Table 3.2).

``preset(name, scale=1.0, seed=0, **overrides)`` builds a lazy dataset whose sizes, class
counts, metadata (subjects, setups, cameras, replications, splits), layouts, rates and shapes
follow the real dataset, so a notebook runs the same code on either; its numbers are never
reproductions. ``scale`` shrinks the sample count (every class is kept); ``overrides`` set any
:class:`~.base.MetaGrid` field (``n_classes``, ``n_subjects``, ``n_samples``, ...) or any field of
the modality's spec (``n_frames``, ``noise_std``, ``layout``, ...). Per-class tuples (families,
interaction classes, counts) are cut to ``n_classes`` when it is overridden.

=============  ======================================================================  ==========
name           mirrors                                                                 item
=============  ======================================================================  ==========
ntu60          NTU RGB+D 60: 60 classes (A50-A60 two-person), 40 subjects, 17 setups,   skeleton
               3 cameras (-45, 0, +45 deg), 2 replications: 56,880 samples, 2x T x 25x3
ntu120         NTU RGB+D 120: 120 classes (+A106-A120 two-person), 106 subjects,        skeleton
               32 setups: 114,480 samples
utd_mhad       UTD-MHAD: 27 right-handed classes (1-21 arms, 22-27 legs), 8 subjects,   dict of
               4 trials: 864 cells; Kinect v1 20 joints at 30 Hz + IMU at 50 Hz on the  skeleton,
               right wrist (classes 1-21) or right thigh (22-27)                        inertial
aril           ARIL: 6 gestures, 16 locations, 1,394 samples of 192 x 52 CSI, 80/20    csi
simitate       Simitate: the 24 sequence kinds of Table 7.2 with its counts (2,120),    mocap
               8 subjects, 120 Hz hand + 2 objects, 80/20
pku_mmd        PKU-MMD: 51 classes (the last 10 two-person), 66 subjects, 3 views,      skeleton,
               1,076 untrimmed sequences with segment labels                           untrimmed
basic_motions  UEA BasicMotions: standing, running, walking, badminton; 4 subjects,     inertial
               80 samples of 100 x 6 at 10 Hz from a wrist-worn watch, 50/50
=============  ======================================================================  ==========

The thesis does not state which PKU-MMD classes are interactions; the last ten are a choice of
this generator. Table 7.2 lists 24 Simitate sequence kinds summing to 2,120 sequences, while
Table 3.2 states 1,938 samples and Chapter 5 26 classes; the preset follows Table 7.2.
"""

from __future__ import annotations

import dataclasses
import math

from .base import MetaGrid
from .csi import CSISpec, SyntheticCSIDataset
from .inertial import SyntheticInertialDataset, SyntheticMultimodalDataset
from .mocap import CLASSES as SIMITATE_CLASSES
from .mocap import MocapSpec, SyntheticMocapDataset
from .motions import ARM_FAMILIES
from .skeleton import SkeletonSpec, SyntheticSkeletonDataset
from .untrimmed import SyntheticUntrimmedDataset, UntrimmedSpec

PRESETS = ("ntu60", "ntu120", "utd_mhad", "aril", "simitate", "pku_mmd", "basic_motions")
NTU_CAMERAS_DEG = (-45.0, 0.0, 45.0)
#: Zero-based labels of NTU's mutual actions A50-A60 and A106-A120.
NTU_TWO_PERSON = tuple(range(49, 60)) + tuple(range(105, 120))
#: UTD-MHAD's actions by the limbs they move (the real class names are not reused).
UTD_FAMILIES = ("arm_swing", "arm_swing", "arm_wave", "both_arms", "arm_swing", "both_arms", "arm_reach",
                "arm_circle", "arm_circle", "arm_circle", "arm_circle", "arm_swing", "arm_reach", "arm_swing",
                "arm_swing", "both_arms", "arm_swing", "arm_reach", "arm_reach", "arm_reach", "arm_swing",
                "running", "walking", "squat_sit", "squat_sit", "squat_sit", "squat_sit")
#: PKU-MMD actions happen in place: no locomotion families.
PKU_CYCLE = ("arm_wave", "arm_reach", "both_arms", "arm_circle", "torso", "arm_swing", "squat_sit", "kick")


def _split(overrides: dict, spec_cls) -> tuple[dict, dict]:
    grid_fields = {f.name for f in dataclasses.fields(MetaGrid)}
    spec_fields = {f.name for f in dataclasses.fields(spec_cls)} if spec_cls else set()
    unknown = set(overrides) - grid_fields - spec_fields
    if unknown:
        raise TypeError(f"unknown preset parameters {sorted(unknown)}")
    return ({k: v for k, v in overrides.items() if k in grid_fields},
            {k: v for k, v in overrides.items() if k in spec_fields})


def _grid(base: dict, over: dict, scale: float, multiple: int = 1) -> MetaGrid:
    """The preset's grid with ``over`` applied; ``scale`` shrinks the sample count (or each class
    count), keeping every class and a multiple of ``multiple`` samples."""
    fields = {**base, **over}
    n_classes = fields["n_classes"]
    if fields.get("class_counts") is not None:
        counts = tuple(fields["class_counts"])[:n_classes]
        if "class_counts" not in over:
            counts = tuple(max(1, int(round(n * scale))) for n in counts)
        fields["class_counts"] = counts
        if "n_replications" not in over:
            sessions = fields.get("n_sessions") or max(fields.get("n_subjects", 1), fields.get("n_setups", 1))
            fields["n_replications"] = max(1, math.ceil(max(counts) / (fields.get("n_cameras", 1) * sessions)))
        fields.pop("n_samples", None)
        return MetaGrid(**fields)
    if "n_samples" in over:
        return MetaGrid(**fields)
    capacity = MetaGrid(**{k: v for k, v in fields.items() if k != "n_samples"}).capacity
    n = min(fields.get("n_samples") or capacity, capacity)
    if scale != 1.0:
        n = max(n_classes, multiple, int(round(n * scale)) // multiple * multiple)
    fields["n_samples"] = min(n, capacity)
    return MetaGrid(**fields)


def _cut(spec_fields: dict, n_classes: int) -> dict:
    out = dict(spec_fields)
    for key in ("families", "class_names"):
        if out.get(key) is not None:
            out[key] = tuple(out[key])[:n_classes]
    if "two_person_classes" in out:
        out["two_person_classes"] = tuple(c for c in out["two_person_classes"] if c < n_classes)
    return out


def preset(name: str, scale: float = 1.0, seed: int = 0, modality: str | None = None, **overrides):
    """A synthetic dataset shaped like ``name`` (one of :data:`PRESETS`); see the module docstring.

    ``modality`` picks one modality of ``utd_mhad`` (``"skeleton"`` or ``"inertial"``; default both,
    paired by index).
    """
    if not 0 < scale <= 1:
        raise ValueError(f"scale must lie in (0, 1], got {scale}")
    if name in ("ntu60", "ntu120"):
        big = name == "ntu120"
        grid_over, spec_over = _split(overrides, SkeletonSpec)
        grid = _grid(dict(n_classes=120 if big else 60, n_subjects=106 if big else 40, n_setups=32 if big else 17,
                          n_cameras=3, n_replications=2, n_sessions=159 if big else 158), grid_over, scale)
        spec = dict(name=f"synthetic-{name}", layout="ntu25", n_persons=2, two_person_classes=NTU_TWO_PERSON,
                    camera_yaws_deg=NTU_CAMERAS_DEG, n_frames=100, rate_hz=30.0)
        return SyntheticSkeletonDataset(SkeletonSpec(grid=grid, **_cut({**spec, **spec_over}, grid.n_classes)), seed)
    if name == "utd_mhad":
        grid_over, spec_over = _split(overrides, SkeletonSpec)
        grid = _grid(dict(n_classes=27, n_subjects=8, n_setups=1, n_cameras=1, n_replications=4), grid_over, scale)
        families = UTD_FAMILIES if grid.n_classes <= 27 else UTD_FAMILIES + tuple(
            ARM_FAMILIES[c % len(ARM_FAMILIES)] for c in range(27, grid.n_classes))
        spec = dict(name="synthetic-utd_mhad", layout="kinect_v1_20", n_persons=1, families=families, n_frames=70,
                    rate_hz=30.0, side="right", left_handed_rate=0.0, name_format="a{action}_s{subject}_t{replication}")
        skeleton = SyntheticSkeletonDataset(SkeletonSpec(grid=grid, **_cut({**spec, **spec_over}, grid.n_classes)), seed)
        inertial = SyntheticInertialDataset(skeleton, rate_hz=50.0)
        return {"skeleton": skeleton, "inertial": inertial, None: SyntheticMultimodalDataset(skeleton, inertial)}[modality]
    if name == "basic_motions":
        grid_over, spec_over = _split(overrides, SkeletonSpec)
        grid = _grid(dict(n_classes=4, n_subjects=4, n_replications=5, split_period=2), grid_over, scale)
        names = ("synthetic standing", "synthetic running", "synthetic walking", "synthetic badminton")
        spec = dict(name="synthetic-basic_motions", layout="ntu25", families=("idle", "running", "walking", "arm_swing"),
                    class_names=names, side="right", n_frames=100, min_frames=100, max_frames=100, length_jitter=0.0,
                    rate_hz=10.0, name_format="s{subject}_{replication}_{action}")
        skeleton = SyntheticSkeletonDataset(SkeletonSpec(grid=grid, **_cut({**spec, **spec_over}, grid.n_classes)), seed)
        return SyntheticInertialDataset(skeleton, rate_hz=10.0, site="wrist_right", name="synthetic-basic_motions")
    if name == "aril":
        grid_over, spec_over = _split(overrides, CSISpec)
        grid = _grid(dict(n_classes=6, n_setups=16, n_replications=15, n_samples=1394, split_period=5), grid_over, scale)
        return SyntheticCSIDataset(CSISpec(grid=grid, **spec_over), seed)
    if name == "simitate":
        grid_over, spec_over = _split(overrides, MocapSpec)
        grid = _grid(dict(n_classes=len(SIMITATE_CLASSES), n_subjects=8, class_counts=tuple(c[2] for c in SIMITATE_CLASSES),
                          split_period=5), grid_over, scale)
        return SyntheticMocapDataset(MocapSpec(grid=grid, **spec_over), seed)
    if name == "pku_mmd":
        take_keys = {"n_subjects", "n_setups", "n_cameras", "n_replications", "n_sessions", "n_samples"}
        takes_over = {k: overrides.pop(k) for k in list(overrides) if k in take_keys}
        untrimmed_over = {k: overrides.pop(k) for k in list(overrides) if k in ("instances", "gap_frames")}
        grid_over, spec_over = _split(overrides, SkeletonSpec)
        classes = _grid(dict(n_classes=51), grid_over, 1.0)
        spec = dict(name="synthetic-pku_mmd", layout="ntu25", n_persons=2, two_person_classes=tuple(range(41, 51)),
                    families=tuple(PKU_CYCLE[c % len(PKU_CYCLE)] for c in range(classes.n_classes)),
                    camera_yaws_deg=NTU_CAMERAS_DEG, n_frames=80, rate_hz=30.0)
        skeleton = SkeletonSpec(grid=classes, **_cut({**spec, **spec_over}, classes.n_classes))
        takes = _grid(dict(n_classes=1, n_subjects=66, n_cameras=3, n_replications=6, n_samples=1076), takes_over, scale,
                      multiple=takes_over.get("n_cameras", 3))
        return SyntheticUntrimmedDataset(UntrimmedSpec(skeleton=skeleton, takes=takes, **untrimmed_over), seed)
    raise KeyError(f"unknown synthetic preset {name!r}; known: {PRESETS}")
