"""SYNTHETIC skeleton sequences: class programs on a kinematic body, seen by a Kinect-like camera.

``SyntheticSkeletonDataset(spec, seed)[i]`` is a ``persons x frames x joints x 3`` float32 Sample
in metres, in a camera frame like Kinect's (``y`` up, ``z`` depth from the camera, 2-3.5 m), in
the joint layout of ``spec.layout`` (``ntu25`` or ``kinect_v1_20``), so the normalisations and
representations written for the real data apply unchanged. It is generated data, never a
recording: ``source`` is ``"synthetic:skeleton"`` and ``Sample.is_synthetic`` is True.

What varies, and with what:

* class (``label``): the motion program (:mod:`.motions`), same for every seed;
* subject: body height and segment proportions, amplitude and speed style, handedness
  (left-handed subjects mirror one-sided classes), noise level;
* setup and camera: the camera's azimuth about the vertical axis (``spec.camera_yaws_deg``
  plus a per-setup offset), distance, height and tilt;
* sample: duration, small perturbations of every program parameter, position and heading,
  joint noise. Where a class is a two-person interaction, the two face each other.

Bone lengths are constant within a sample up to the joint noise (``spec.noise_std``).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import cached_property, lru_cache

import numpy as np

from ..layouts import get_layout
from ..sample import SKELETON_AXES, Sample
from .base import STREAM_NOISE, STREAM_SETUP, STREAM_SUBJECT, STREAM_VIEW, MetaGrid, SyntheticDataset
from .kinematics import (FEET, REST_POSE, SEGMENT_GROUPS, body_offsets, forward_kinematics, layout_joint_indices,
                         rotation_x, rotation_y, rotation_yxz)
from .motions import DOFS, SIDED, ClassMotion, Program, class_table, dof, local_rotation_angles

_YAW, _FWD, _LAT = dof("root.yaw"), dof("root.fwd"), dof("root.lat")


@dataclass(frozen=True)
class SkeletonSpec:
    """What a synthetic skeleton dataset looks like (all sizes are parameters)."""

    grid: MetaGrid
    name: str = "synthetic-skeleton"
    layout: str = "ntu25"
    n_persons: int = 1  # size of the person axis (2 for NTU-like data; absent persons are zeros)
    two_person_classes: tuple[int, ...] = ()  # zero-based labels of interaction classes
    families: tuple[str, ...] | None = None  # motion family per class (None: motions.DEFAULT_CYCLE)
    n_frames: int = 100  # mean sequence length
    length_jitter: float = 0.15  # log-normal sd of the per-sample duration
    min_frames: int = 20
    max_frames: int = 300
    rate_hz: float = 30.0
    noise_std: float = 0.004  # metres, per coordinate (Kinect joints jitter by millimetres)
    camera_yaws_deg: tuple[float, ...] = (0.0,)  # azimuth of camera c (one-based) is entry c - 1
    distance_m: tuple[float, float] = (2.2, 3.3)
    class_seed: int = 0  # the class programs; independent of the sample seed
    side: str | None = None  # force one-sided classes to "right" or "left" (None: drawn per class)
    class_names: tuple[str, ...] | None = None  # replaces the generated names
    left_handed_rate: float = 0.12  # share of subjects who mirror one-sided classes
    name_format: str = "S{setup:03d}C{camera:03d}P{subject:03d}R{replication:03d}A{action:03d}"

    def __post_init__(self):
        get_layout(self.layout)
        if self.two_person_classes and self.n_persons < 2:
            raise ValueError("two_person_classes need n_persons >= 2")
        if len(self.camera_yaws_deg) < self.grid.n_cameras:
            raise ValueError(f"camera_yaws_deg gives {len(self.camera_yaws_deg)} azimuths for {self.grid.n_cameras} cameras")


@dataclass(frozen=True)
class Subject:
    height_m: float
    segment_scale: dict
    amp_scale: float
    speed: float  # > 1 performs faster
    left_handed: bool
    noise_scale: float
    lean: float  # habitual forward lean of the spine (rad)

    @cached_property
    def offsets(self) -> np.ndarray:
        return body_offsets(self.height_m, self.segment_scale)


@dataclass(frozen=True)
class View:
    """Camera pose relative to the scene: azimuth about the vertical, distance, height, tilt, lateral offset."""

    yaw: float
    distance: float
    height: float
    pitch: float
    lateral: float

    def to_camera(self, p: np.ndarray) -> np.ndarray:
        """World (floor frame, y up) -> camera frame (x, y up, z depth): rotate the scene about the
        vertical through its centre, move it in front of the camera, tilt."""
        r = rotation_x(self.pitch) @ rotation_y(self.yaw)
        t = rotation_x(self.pitch) @ np.array([self.lateral, -self.height, self.distance])
        return p @ r.T + t


@dataclass(frozen=True)
class PersonMotion:
    subject: Subject
    program: Program  # realised (jittered) program
    base_yaw: float  # heading in the world at u = 0 (0 faces the camera)
    base_pos: np.ndarray  # floor point under the pelvis at u = 0


@dataclass(frozen=True)
class Performance:
    """Everything random about one sample; rendering it at any rate gives consistent modalities."""

    persons: tuple[PersonMotion, ...]
    duration_s: float
    n_frames: int
    view: View
    noise_std: float
    extra: dict = field(default_factory=dict)


def render_person(person: PersonMotion, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """World positions (T, 25, 3) of the canonical body and its rotation slots (T, 13, 3, 3)."""
    values = person.program.evaluate(u)
    values[:, dof("spine_mid.flex")] += person.subject.lean
    ang = local_rotation_angles(values)
    local = rotation_yxz(ang[..., 0], ang[..., 1], ang[..., 2])
    yaw = person.base_yaw + values[:, _YAW]
    root_rot = rotation_y(yaw)
    step = np.stack([values[:, _LAT], np.zeros(len(u)), -values[:, _FWD]], axis=1)
    offsets = person.subject.offsets
    root_pos = person.base_pos + offsets[0] + np.einsum("tab,tb->ta", root_rot, step)
    pos, slots = forward_kinematics(offsets, local, root_rot, root_pos)
    # keep the lower foot on the floor: squatting lowers the pelvis, a kick lifts one leg only
    rest_floor = REST_POSE[list(FEET), 1].min() * person.subject.height_m
    pos[..., 1] -= (pos[:, list(FEET), 1].min(axis=1) - rest_floor)[:, None]
    return pos, slots


@lru_cache(maxsize=16)
def _classes(spec: SkeletonSpec) -> tuple[ClassMotion, ...]:
    return class_table(spec.grid.n_classes, spec.class_seed, spec.families, frozenset(spec.two_person_classes),
                       spec.side, spec.n_frames / spec.rate_hz, spec.class_names)


class SyntheticSkeletonDataset(SyntheticDataset):
    """Lazy synthetic skeleton dataset; ``ds[i]`` depends only on ``(seed, i)`` and the spec."""

    modality = "skeleton"

    def __init__(self, spec: SkeletonSpec, seed: int = 0):
        self.spec = spec
        self.classes = _classes(spec)
        super().__init__(spec.grid, seed, spec.name, [c.name for c in self.classes])
        self._layout_index = layout_joint_indices(spec.layout)
        # a DoF at a joint the layout lacks would bend a layout bone (Kinect v1 has no neck)
        absent = set(get_layout("ntu25").joints) - {get_layout("ntu25").joints[j] for j in self._layout_index}
        self._frozen_dofs = np.array([k for k, n in enumerate(DOFS) if n.split(".")[0] in absent], dtype=int)
        self._subjects: dict[int, Subject] = {}
        self._views: dict[tuple[int, int], View] = {}

    # -- per-subject and per-view parameters (cached: a handful of each) -------------------------
    def subject(self, subject: int) -> Subject:
        if subject not in self._subjects:
            r = np.random.default_rng([self.seed, STREAM_SUBJECT, subject])
            self._subjects[subject] = Subject(
                height_m=float(np.clip(r.normal(1.70, 0.09), 1.45, 1.98)),
                segment_scale={g: float(1.0 + 0.03 * r.standard_normal()) for g in SEGMENT_GROUPS},
                amp_scale=float(np.exp(0.12 * r.standard_normal())), speed=float(np.exp(0.12 * r.standard_normal())),
                left_handed=bool(r.random() < self.spec.left_handed_rate), noise_scale=float(r.uniform(0.7, 1.3)), lean=float(r.normal(0, 0.04)))
        return self._subjects[subject]

    def view(self, setup: int, camera: int) -> View:
        key = (setup, camera)
        if key not in self._views:
            rs = np.random.default_rng([self.seed, STREAM_SETUP, setup])
            yaw_offset, base_distance = rs.normal(0, np.radians(8)), rs.uniform(*self.spec.distance_m)
            height, pitch = rs.uniform(0.7, 1.3), rs.normal(0, np.radians(3))
            rc = np.random.default_rng([self.seed, STREAM_VIEW, setup, camera])
            self._views[key] = View(
                yaw=float(np.radians(self.spec.camera_yaws_deg[camera - 1]) + yaw_offset + rc.normal(0, np.radians(2))),
                distance=float(np.clip(base_distance + rc.normal(0, 0.1), 1.5, 4.5)), height=float(height),
                pitch=float(pitch), lateral=float(rc.normal(0, 0.1)))
        return self._views[key]

    # -- one sample -------------------------------------------------------------------------------
    def performance(self, i: int) -> Performance:
        """The random realisation of index ``i`` (shared by every modality rendered from it)."""
        cells = self.metadata(i)
        return self._realise(i, cells)

    def _realise(self, i: int, cells: dict) -> Performance:
        spec, motion = self.spec, self.classes[cells["label"]]
        subject = self.subject(cells["subject"])
        r = self.rng(i)
        factor = motion.duration / subject.speed * np.exp(spec.length_jitter * r.standard_normal())
        n_frames = int(np.clip(round(spec.n_frames * factor), spec.min_frames, spec.max_frames))
        yaw0 = r.normal(0, np.radians(5))
        pos0 = np.array([r.normal(0, 0.1), 0.0, r.normal(0, 0.1)])
        programs = motion.programs
        mirrored = subject.left_handed and len(programs) == 1 and motion.family in SIDED
        if mirrored:
            programs = (programs[0].mirrored(),)
        persons = []
        if len(programs) == 1:
            persons.append(PersonMotion(subject, self._jitter(programs[0], r, subject), yaw0, pos0))
        else:  # two people facing each other; the partner is another subject of the same grid
            gap = r.uniform(0.9, 1.5)
            partner = self.subject(int((cells["subject"] + cells["label"]) % self.grid.n_subjects) + 1)
            side = np.array([gap / 2, 0.0, 0.0])
            persons.append(PersonMotion(subject, self._jitter(programs[0], r, subject), yaw0 - np.pi / 2, pos0 - side))
            persons.append(PersonMotion(partner, self._jitter(programs[1], r, partner), yaw0 + np.pi / 2, pos0 + side))
        return Performance(tuple(persons), (n_frames - 1) / spec.rate_hz, n_frames,
                           self.view(cells["setup"], cells["camera"]), spec.noise_std * subject.noise_scale,
                           {"mirrored": mirrored})

    def _jitter(self, program: Program, r: np.random.Generator, subject: Subject) -> Program:
        program = program.jitter(r, amp_scale=subject.amp_scale)
        if len(self._frozen_dofs):
            program = replace(program, amp=np.where(np.isin(program.dof, self._frozen_dofs), 0.0, program.amp),
                              offset=np.where(np.isin(program.dof, self._frozen_dofs), 0.0, program.offset))
        return program

    def render(self, perf: Performance, r: np.random.Generator | None = None) -> np.ndarray:
        """Camera-frame joints (n_persons, T, V, 3), float32; noise is added when ``r`` is given."""
        u = np.linspace(0.0, 1.0, perf.n_frames)
        out = np.zeros((self.spec.n_persons, perf.n_frames, len(self._layout_index), 3))
        for m, person in enumerate(perf.persons):
            pos, _ = render_person(person, u)
            out[m] = perf.view.to_camera(pos[:, self._layout_index])
        if r is not None and perf.noise_std > 0:
            n = len(perf.persons)
            out[:n] += perf.noise_std * r.standard_normal(out[:n].shape)
        return out.astype(np.float32)

    def _make(self, i: int, cells: dict) -> Sample:
        perf = self._realise(i, cells)
        data = self.render(perf, self.rng(i, stream=STREAM_NOISE))
        return self._sample(data, perf, cells)

    def _sample(self, data: np.ndarray, perf: Performance, cells: dict) -> Sample:
        label = cells["label"]
        name = self.spec.name_format.format(action=label + 1, **cells)
        return Sample(
            data=data, axes=SKELETON_AXES, modality="skeleton", label=label, label_name=self.class_names[label],
            dataset=self.name, layout=self.spec.layout, subject=cells["subject"], setup=cells["setup"],
            camera=cells["camera"], replication=cells["replication"], rate_hz=self.spec.rate_hz,
            source="synthetic:skeleton",
            extra={"name": name, "n_persons": len(perf.persons), "split": cells["split"],
                   "body_height_m": tuple(p.subject.height_m for p in perf.persons),
                   "left_handed": perf.persons[0].subject.left_handed,
                   "view_yaw_deg": float(np.degrees(perf.view.yaw)), "camera_distance_m": perf.view.distance})
