"""SYNTHETIC motion-capture hand and object trajectories, Simitate-like (thesis Ch. 7, Table 7.2).

Not Simitate data. Each class is a short manipulation *script* over the demonstrator's right hand
and up to two objects (:data:`CLASSES`: the 24 sequence kinds of Table 7.2, in its four
complexity groups, with its per-class counts and mean durations), e.g. *pick*: move to the
object, grasp, lift, hold. Hand moves are minimum-jerk (quintic) segments between waypoints;
drawings follow their parametric curve; a grasped object follows the hand rigidly, a thrown one
flies ballistically, a door handle turns about its hinge. Per sample: object and target
positions on the table, shape size, number of strokes, duration, a smooth personal wobble and
millimetre marker noise.

World frame as the motion-capture ``/tf`` world: metres, ``z`` up, the person at the origin
facing ``+x``, the table top at 0.75 m. Sampled at 120 Hz. A sample is a ``T x 9`` float32
Sample: ``hand_x, hand_y, hand_z, object1_x, ..., object2_z``; an object a class does not use
is all zeros (absent, like an absent NTU body). ``source="synthetic:mocap"``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from ..sample import SIGNAL_AXES, Sample
from .base import MetaGrid, SyntheticDataset

TABLE_Z = 0.75
#: (name, complexity group, sequences in Table 7.2, mean length in s in Table 7.2, objects used)
CLASSES = (
    ("circle", "basic motions", 104, 6.83, 0), ("rectangle", "basic motions", 105, 6.84, 0),
    ("heart", "basic motions", 85, 6.85, 0), ("triangle", "basic motions", 85, 6.85, 0),
    ("zickzack", "basic motions", 85, 6.83, 0),
    ("reach", "motions", 79, 7.97, 1), ("move", "motions", 79, 7.96, 1), ("push", "motions", 30, 9.40, 1),
    ("pick", "motions", 79, 7.97, 1), ("place", "motions", 79, 7.96, 1), ("pour", "motions", 224, 8.25, 2),
    ("stack", "motions", 63, 14.63, 2), ("wipe", "motions", 31, 29.06, 1), ("mix", "motions", 33, 14.36, 2),
    ("ironing", "complex", 92, 31.74, 2), ("clean", "complex", 92, 28.11, 2), ("throw", "complex", 50, 6.84, 1),
    ("cut", "complex", 49, 19.37, 1), ("open", "complex", 40, 9.37, 2), ("close", "complex", 20, 4.34, 2),
    ("rearrange", "sequential", 65, 19.33, 2), ("pick and place", "sequential", 409, 14.21, 1),
    ("place into", "sequential", 60, 10.67, 2), ("bring", "sequential", 82, 21.02, 1),
)
CHANNELS = ("hand_x", "hand_y", "hand_z", "object1_x", "object1_y", "object1_z", "object2_x", "object2_y", "object2_z")


def _mj(tau: np.ndarray) -> np.ndarray:
    return tau ** 3 * (tau * (6 * tau - 15) + 10)


class _Script:
    """Builds a hand trajectory from segments of relative duration and records grasps."""

    def __init__(self, start: np.ndarray):
        self.segments: list[tuple[float, Callable[[np.ndarray], np.ndarray]]] = []
        self.events: list[tuple[float, str, int]] = []  # (time in script units, "grab"/"release"/"throw", object)
        self.pos = np.asarray(start, dtype=float)
        self.t = 0.0

    def move(self, target, dur: float = 1.0) -> "_Script":
        a, b = self.pos.copy(), np.asarray(target, dtype=float)
        self.segments.append((dur, lambda tau: a + (b - a) * _mj(tau)[:, None]))
        self.pos, self.t = b, self.t + dur
        return self

    def hold(self, dur: float = 0.3) -> "_Script":
        p = self.pos.copy()
        self.segments.append((dur, lambda tau: np.broadcast_to(p, (len(tau), 3))))
        self.t += dur
        return self

    def curve(self, fn: Callable[[np.ndarray], np.ndarray], dur: float) -> "_Script":
        """Follow ``fn(s)`` for s in [0, 1] (fn(0) must be the current position)."""
        self.segments.append((dur, lambda tau: fn(_mj(tau) * 0.15 + tau * 0.85)))
        self.pos, self.t = fn(np.ones(1))[0], self.t + dur
        return self

    def event(self, kind: str, obj: int) -> "_Script":
        self.events.append((self.t, kind, obj))
        return self

    def render(self, t: np.ndarray) -> np.ndarray:
        """Hand positions at times ``t`` in [0, 1] (fractions of the whole script)."""
        bounds = np.concatenate([[0.0], np.cumsum([d for d, _ in self.segments])]) / self.t
        seg = np.clip(np.searchsorted(bounds, t, side="right") - 1, 0, len(self.segments) - 1)
        out = np.empty((len(t), 3))
        for k, (_, fn) in enumerate(self.segments):
            sel = seg == k
            if sel.any():
                out[sel] = fn(np.clip((t[sel] - bounds[k]) / (bounds[k + 1] - bounds[k]), 0.0, 1.0))
        return out


def _shape(name: str, size: float, centre: np.ndarray) -> Callable[[np.ndarray], np.ndarray]:
    """A drawing in the vertical plane in front of the person (y to the left, z up), starting at s = 0."""
    def polygon(points):
        pts = np.asarray(points, dtype=float)
        seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
        cum = np.concatenate([[0], np.cumsum(seg)]) / seg.sum()
        return lambda s: np.stack([np.interp(s, cum, pts[:, 0]), np.interp(s, cum, pts[:, 1])], axis=1)

    if name == "circle":
        f2 = lambda s: np.stack([np.sin(2 * np.pi * s), 1 - np.cos(2 * np.pi * s)], axis=1) * 0.5  # noqa: E731
    elif name == "heart":
        def f2(s):
            a = 2 * np.pi * s
            return np.stack([16 * np.sin(a) ** 3, 13 * np.cos(a) - 5 * np.cos(2 * a) - 2 * np.cos(3 * a) - 3 * np.cos(4 * a) - 3],
                            axis=1) / 32.0
    else:
        f2 = polygon({"rectangle": [(0, 0), (0.5, 0), (0.5, 0.7), (-0.5, 0.7), (-0.5, 0), (0, 0)],
                      "triangle": [(0, 0), (0.5, 0), (0, 0.8), (-0.5, 0), (0, 0)],
                      "zickzack": [(0, 0), (0.2, 0.6), (0.4, 0), (0.6, 0.6), (0.8, 0), (1.0, 0.6)]}[name])
    return lambda s: centre + size * np.concatenate([np.zeros((len(s), 1)), f2(np.asarray(s))], axis=1)


def _script(name: str, r: np.random.Generator, objects: np.ndarray) -> tuple[_Script, np.ndarray]:
    """The hand script of one class, and the objects' initial positions (possibly moved, e.g. a door)."""
    rest = np.array([0.25, -0.25, 0.95])
    up = np.array([0.0, 0.0, 1.0])
    s = _Script(rest)
    o1, o2 = objects
    target = np.array([r.uniform(0.4, 0.8), r.uniform(-0.4, 0.4), TABLE_Z + 0.04])
    if name in ("circle", "rectangle", "heart", "triangle", "zickzack"):
        centre = np.array([0.5, r.uniform(-0.15, 0.05), r.uniform(0.95, 1.2)])
        shape = _shape(name, r.uniform(0.25, 0.4), centre)
        s.move(shape(np.zeros(1))[0], 1.0)
        for _ in range(int(r.integers(1, 3))):
            s.curve(shape, 3.0 if name == "zickzack" else 3.5)
        s.move(rest, 1.0)
    elif name == "reach":
        s.move(o1 + 0.08 * up, 1.5).hold(0.6).move(rest, 1.5)
    elif name in ("move", "pick and place"):
        lift = 0.15 if name == "move" else 0.3
        s.move(o1, 1.2).event("grab", 0).move(o1 + lift * up, 0.8).move(target + lift * up, 1.5).move(target, 0.8)
        s.event("release", 0).move(rest, 1.2)
    elif name == "push":
        direction = np.array([r.uniform(0.15, 0.3), r.uniform(-0.2, 0.2), 0.0])
        s.move(o1 - 0.05 * direction / np.linalg.norm(direction), 1.2).event("grab", 0).move(o1 + direction, 2.0)
        s.event("release", 0).move(rest, 1.2)
    elif name == "pick":
        s.move(o1, 1.2).event("grab", 0).move(o1 + r.uniform(0.15, 0.3) * up, 1.0).hold(1.0)
    elif name == "place":
        s = _Script(o1).event("grab", 0).move(target, 1.5).event("release", 0).move(rest, 1.2)
    elif name in ("pour", "mix"):
        s.move(o1, 1.0).event("grab", 0).move(o2 + 0.2 * up, 1.2)
        n, radius = (1, 0.03) if name == "pour" else (int(r.integers(5, 10)), 0.05)
        c = o2 + 0.2 * up
        circle = lambda q: c + radius * np.stack([np.sin(2 * np.pi * n * q), 1 - np.cos(2 * np.pi * n * q), 0 * q], axis=1)  # noqa: E731
        s.curve(circle, 1.5 * n if name == "mix" else 2.0).move(o1, 1.2).event("release", 0).move(rest, 1.0)
    elif name == "stack":
        s.move(o1, 1.2).event("grab", 0).move(o1 + 0.2 * up, 0.8).move(o2 + 0.25 * up, 1.5).move(o2 + 0.08 * up, 1.0)
        s.event("release", 0).move(rest, 1.5)
    elif name in ("wipe", "ironing", "clean", "cut"):
        stroke = {"wipe": 0.25, "ironing": 0.45, "clean": 0.2, "cut": 0.1}[name] * r.uniform(0.8, 1.2)
        n = int(r.integers(8, 15))
        s.move(o1, 1.0).event("grab", 0)
        for k in range(n):
            if name == "cut":  # knife strokes down and up, moving along the object
                s.move(s.pos - stroke * up + [0, 0.01, 0], 0.6).move(s.pos + stroke * up, 0.6)
            else:
                axis = np.array([0.0, 1.0, 0.0]) if name != "clean" else np.array([-1.0, 0.0, 0.0])
                s.move(s.pos + (stroke if k % 2 == 0 else -stroke) * axis, 0.9)
        s.move(o1, 1.0).event("release", 0).move(rest, 1.0)
    elif name == "throw":
        s.move(o1, 1.0).event("grab", 0).move(rest + [-0.2, 0, 0.3], 1.0).move(rest + [0.4, 0, 0.45], 0.25)
        s.event("throw", 0).move(rest, 1.0)
    elif name in ("open", "close"):  # a handle at radius 0.6 m about a vertical hinge at object 2
        angle = r.uniform(1.0, 1.6)
        a0, a1 = (0.0, angle) if name == "open" else (angle, 0.0)
        handle = lambda a: o2 + 0.6 * np.stack([-np.cos(a), np.sin(a), 0 * a], axis=1)  # noqa: E731
        start = handle(np.array([a0]))[0]
        s.move(start, 1.2).event("grab", 0).curve(lambda q: handle(a0 + (a1 - a0) * q), 2.0).event("release", 0)
        s.move(rest, 1.2)
        o1 = start
    elif name == "rearrange":
        t2 = np.array([r.uniform(0.4, 0.8), r.uniform(-0.4, 0.4), TABLE_Z + 0.04])
        for k, (o, tgt) in enumerate(((o1, target), (o2, t2))):
            s.move(o, 1.2).event("grab", k).move(o + 0.15 * up, 0.6).move(tgt + 0.15 * up, 1.2).move(tgt, 0.6)
            s.event("release", k)
        s.move(rest, 1.2)
    elif name == "place into":
        s.move(o1, 1.2).event("grab", 0).move(o1 + 0.25 * up, 0.8).move(o2 + 0.25 * up, 1.5).move(o2 + 0.03 * up, 1.0)
        s.event("release", 0).move(rest, 1.2)
    elif name == "bring":  # carry across the apartment: the person walks, the hand goes with them
        far = np.array([r.uniform(2.0, 4.0), r.uniform(-2.0, 2.0), TABLE_Z + 0.05])
        s.move(o1, 1.2).event("grab", 0).move(o1 + 0.2 * up, 0.8).move(far + 0.2 * up, 6.0).move(far, 0.8)
        s.event("release", 0).move(far + [-0.3, -0.2, 0.2], 1.2)
    else:
        raise ValueError(f"no script for class {name!r}")
    return s, np.stack([o1, o2])


def _objects(script: _Script, hand: np.ndarray, t: np.ndarray, initial: np.ndarray, rate_hz: float) -> np.ndarray:
    """Object positions (T, 2, 3): at rest, or rigidly with the hand between grab and release."""
    out = np.broadcast_to(initial, (len(t), 2, 3)).copy()
    grabbed: dict[int, float] = {}
    for time, kind, obj in script.events:
        u = time / script.t
        if kind == "grab":
            grabbed[obj] = u
            continue
        g = grabbed.pop(obj)
        k0 = int(np.searchsorted(t, g))
        sel = (t >= g) & (t <= u)
        out[sel, obj] = hand[sel] + (initial[obj] - hand[min(k0, len(t) - 1)])
        after = t > u
        if not after.any():
            continue
        k1 = max(int(np.searchsorted(t, u)) - 1, 1)
        release = out[k1, obj]
        if kind == "throw":  # ballistic flight from the release velocity until the floor
            v = (hand[k1] - hand[k1 - 1]) * rate_hz
            dt = (t[after] - t[k1]) * script_seconds(t, rate_hz)
            flight = release + v * dt[:, None] + 0.5 * np.array([0, 0, -9.81]) * dt[:, None] ** 2
            flight[:, 2] = np.maximum(flight[:, 2], 0.0)
            landed = np.maximum.accumulate(flight[:, 2] <= 0.0)
            flight[landed, :2] = flight[np.argmax(landed) if landed.any() else 0, :2]
            out[after, obj] = flight
        else:
            out[after, obj] = release
    for obj, g in grabbed.items():  # still held at the end
        sel = t >= g
        k0 = int(np.searchsorted(t, g))
        out[sel, obj] = hand[sel] + (initial[obj] - hand[min(k0, len(t) - 1)])
    return out


def script_seconds(t: np.ndarray, rate_hz: float) -> float:
    """Length in seconds of a sample whose normalised times are ``t`` (t[-1] == 1)."""
    return (len(t) - 1) / rate_hz


@dataclass(frozen=True)
class MocapSpec:
    grid: MetaGrid
    name: str = "synthetic-simitate"
    rate_hz: float = 120.0
    duration_scale: float = 1.0  # < 1 shortens every sequence (smoke profiles)
    noise_std: float = 0.0005  # metres; optical motion capture is sub-millimetre
    wobble_m: float = 0.006  # smooth personal deviation from the ideal path
    classes: tuple = CLASSES

    def __post_init__(self):
        if self.grid.n_classes > len(self.classes):
            raise ValueError(f"{self.grid.n_classes} classes but {len(self.classes)} scripts")


class SyntheticMocapDataset(SyntheticDataset):
    """Lazy Simitate-like hand/object trajectories; ``ds[i]`` depends only on ``(seed, i)``."""

    modality = "mocap"

    def __init__(self, spec: MocapSpec, seed: int = 0):
        super().__init__(spec.grid, seed, spec.name, [f"synthetic {c[0]}" for c in spec.classes[: spec.grid.n_classes]])
        self.spec = spec

    def _make(self, i: int, cells: dict) -> Sample:
        spec, r = self.spec, self.rng(i)
        name, group, _, mean_s, n_objects = spec.classes[cells["label"]]
        objects = np.stack([[r.uniform(0.45, 0.75), r.uniform(-0.35, 0.35), TABLE_Z + 0.04] for _ in range(2)])
        if np.linalg.norm(objects[0] - objects[1]) < 0.2:  # keep the two objects apart
            objects[1, 1] = objects[0, 1] + np.sign(objects[0, 1] or 1.0) * -0.3
        if name in ("open", "close"):
            objects[1] = [0.9, r.uniform(-0.8, -0.4), 1.0]  # the hinge of a door or lid
        script, initial = _script(name, r, objects)
        seconds = mean_s * np.exp(0.15 * r.standard_normal()) * spec.duration_scale
        n = max(int(round(seconds * spec.rate_hz)), 24)
        t = np.linspace(0.0, 1.0, n)
        hand = script.render(t)
        w = r.uniform(0.3, 1.5, 3) * 2 * np.pi * seconds
        wobble = spec.wobble_m * np.sin(np.outer(t, w) + r.uniform(0, 2 * np.pi, 3))
        hand = hand + wobble
        objs = _objects(script, hand, t, initial, spec.rate_hz)
        data = np.concatenate([hand, objs.reshape(n, 6)], axis=1)
        data += spec.noise_std * r.standard_normal(data.shape)
        data[:, 3 + 3 * n_objects:] = 0.0  # objects the class does not use are absent
        return Sample(data=data.astype(np.float32), axes=SIGNAL_AXES, modality="mocap", label=cells["label"],
                      label_name=self.class_names[cells["label"]], dataset=self.name, subject=cells["subject"],
                      replication=cells["replication"], rate_hz=spec.rate_hz, source="synthetic:mocap",
                      channel_names=CHANNELS,
                      extra={"name": f"{name.replace(' ', '_')}_s{cells['subject']}_{cells['replication']:03d}",
                             "group": group, "n_objects": n_objects, "split": cells["split"]})
