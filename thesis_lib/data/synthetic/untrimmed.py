"""SYNTHETIC untrimmed skeleton sequences with segment labels, PKU-MMD-like (thesis Ch. 6).

Not PKU-MMD data. A *performance* is one long take: a subject performs ``n_instances`` actions
of random classes (the programs of :mod:`.motions`) separated by idle gaps, in which the body
blends from where the last action ended to where the next one starts while it sways a little.
Like PKU-MMD's three Kinects recording one take at once, every performance is seen from
``n_views`` cameras: index ``i`` is performance ``i // n_views`` in view ``i % n_views``, so a
cross-view split sees the same actions from another side. A sample is a ``2 x T x 25 x 3``
float32 skeleton Sample (the second person is present only around interaction instances and
zero elsewhere, as in PKU-MMD's files) with ``extra["segments"]``, an ``(n, 4)`` int64 array
``label, start, end, confidence``: label zero-based, frames ``start`` (inclusive) to ``end``
(exclusive), so ``data[:, start:end]`` is the instance; instances never overlap and lie inside
the sequence. Confidence is 2 ("certain"), 1 for a few, as in PKU-MMD's label files.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..sample import SKELETON_AXES, Sample
from .base import STREAM_NOISE, MetaGrid
from .motions import DOFS
from .skeleton import PersonMotion, SkeletonSpec, SyntheticSkeletonDataset, render_person


@dataclass(frozen=True)
class UntrimmedSpec:
    """``skeleton`` gives the classes (its ``grid.n_classes``), body and camera model; ``takes``
    indexes the samples: ``n_cameras`` views of each take (3 for PKU-MMD's L, M, R), and the
    subject, setup and replication of each take (its ``n_classes`` must be 1)."""

    skeleton: SkeletonSpec
    takes: MetaGrid
    instances: tuple[int, int] = (15, 25)  # instances per take, inclusive range
    gap_frames: tuple[int, int] = (15, 80)  # idle frames before, between and after instances
    view_names: tuple[str, ...] = ("L", "M", "R")

    def __post_init__(self):
        if self.takes.n_classes != 1:
            raise ValueError("takes must be a MetaGrid with n_classes=1 (a take holds many classes)")
        if self.takes.n_cameras > len(self.view_names):
            raise ValueError(f"{self.takes.n_cameras} views but {len(self.view_names)} view names")
        if self.skeleton.n_persons < 2 and self.skeleton.two_person_classes:
            raise ValueError("interaction classes need n_persons >= 2")


class SyntheticUntrimmedDataset(SyntheticSkeletonDataset):
    """Lazy PKU-MMD-like untrimmed dataset; ``ds[i]`` depends only on ``(seed, i)``.

    All views of a take share its script (``rng([seed, 0, take])``); only the camera differs.
    """

    def __init__(self, spec: UntrimmedSpec, seed: int = 0):
        super().__init__(spec.skeleton, seed)
        self.untrimmed = spec
        self.grid = spec.takes

    def metadata(self, i: int) -> dict:
        cells = super().metadata(i)
        cells.update(label=None, take=self._index(i) // self.grid.n_cameras)
        return cells

    @property
    def meta(self) -> dict:
        cells = self.grid.cells(np.arange(len(self)))
        out = {k: np.asarray(cells[k], dtype=np.int64) for k in ("subject", "setup", "camera", "replication")}
        out["take"] = np.arange(len(self)) // self.grid.n_cameras
        return out

    def _take(self, take: int, subject_id: int) -> tuple[list, np.ndarray, int]:
        """The script of one take: per-frame DoF values of the actor (and partner), the segments."""
        spec, r = self.untrimmed, self.rng(take)
        subject = self.subject(subject_id)
        n = int(r.integers(spec.instances[0], spec.instances[1] + 1))
        labels = r.integers(0, len(self.classes), n)
        chunks, partner_chunks, segments, frame = [], [], [], 0
        prev = np.zeros(len(DOFS))
        for label in labels:
            gap = int(r.integers(spec.gap_frames[0], spec.gap_frames[1] + 1))
            motion = self.classes[int(label)]
            length = int(np.clip(round(self.spec.n_frames * motion.duration / subject.speed
                                       * np.exp(self.spec.length_jitter * r.standard_normal())),
                                 self.spec.min_frames, self.spec.max_frames))
            u = np.linspace(0.0, 1.0, length)
            values = self._jitter(motion.programs[0], r, subject).evaluate(u)
            blend = np.linspace(0.0, 1.0, gap + 2)[1:-1, None]
            sway = 0.02 * np.sin(np.linspace(0, np.pi * gap / 30, gap))[:, None] * (np.arange(len(DOFS)) == 0)
            chunks += [(1 - blend) * prev + blend * values[0] + sway, values]
            partner = None
            if len(motion.programs) > 1:
                partner = self._jitter(motion.programs[1], r, self.subject(subject_id % self.grid.n_subjects + 1)).evaluate(u)
            partner_chunks += [None, partner]
            confidence = 2 if r.random() > 0.03 else 1
            segments.append((int(label), frame + gap, frame + gap + length, confidence))
            frame += gap + length
            prev = values[-1]
        tail = int(r.integers(spec.gap_frames[0], spec.gap_frames[1] + 1))
        chunks.append(np.linspace(1.0, 0.0, tail)[:, None] * prev)
        partner_chunks.append(None)
        return [chunks, partner_chunks], np.array(segments, dtype=np.int64), r

    def _make(self, i: int, cells: dict) -> Sample:
        (chunks, partner_chunks), segments, r = self._take(cells["take"], cells["subject"])
        values = np.concatenate(chunks)
        total = len(values)
        subject = self.subject(cells["subject"])
        view = self.view(cells["setup"], cells["camera"])
        u = np.arange(total, dtype=float)
        actor = PersonMotion(subject, _hold(values), r.normal(0, np.radians(5)), np.zeros(3))
        data = np.zeros((self.spec.n_persons, total, len(self._layout_index), 3))
        pos, _ = render_person(actor, u)
        data[0] = view.to_camera(pos[:, self._layout_index])
        if self.spec.n_persons > 1:
            starts = np.cumsum([0] + [len(c) for c in chunks[:-1]])
            partner_sub = self.subject(cells["subject"] % self.grid.n_subjects + 1)
            for start, p_values, c in zip(starts, partner_chunks, chunks):
                if p_values is None:
                    continue
                partner = PersonMotion(partner_sub, _hold(p_values), np.pi / 2, np.array([1.2, 0.0, 0.0]))
                ppos, _ = render_person(partner, np.arange(len(c), dtype=float))
                data[1, start:start + len(c)] = view.to_camera(ppos[:, self._layout_index])
        noise = self.rng(i, STREAM_NOISE)
        present = np.any(data != 0, axis=(2, 3), keepdims=True)
        data += self.spec.noise_std * subject.noise_scale * noise.standard_normal(data.shape) * present
        take_name = f"{cells['take'] + 1:04d}-{self.untrimmed.view_names[cells['camera'] - 1]}"
        return Sample(data=data.astype(np.float32), axes=SKELETON_AXES, modality="skeleton", dataset=self.name,
                      layout=self.spec.layout, subject=cells["subject"], setup=cells["setup"], camera=cells["camera"],
                      replication=cells["replication"], rate_hz=self.spec.rate_hz, source="synthetic:untrimmed",
                      extra={"name": take_name, "segments": segments, "take": cells["take"],
                             "view_yaw_deg": float(np.degrees(view.yaw))})


def _hold(values: np.ndarray) -> "_Table":
    return _Table(values)


class _Table:
    """Stands in for a :class:`~.motions.Program` in :func:`render_person`: evaluated at frame
    numbers ``u = 0..T-1`` it returns the take's precomputed DoF values."""

    def __init__(self, values: np.ndarray):
        self.values = values

    def evaluate(self, u: np.ndarray) -> np.ndarray:
        return self.values[u.astype(int)].copy()
