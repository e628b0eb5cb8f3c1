"""SYNTHETIC Wi-Fi CSI amplitude fingerprints, ARIL-like (52 subcarriers x 192 samples, 6 hand gestures).

Not ARIL data and not a claim about ARIL's hardware: a small multipath model that gives
class-dependent, frequency-correlated amplitude patterns. Per location (``setup``): transmitter
and receiver positions and a few static paths (delay, complex gain). Per sample: a hand moves
along the gesture's path (:data:`GESTURES`: circle, up, cross, left, down, right) in a vertical
plane in front of the person, with a person-specific size, speed profile and start time. The
channel of subcarrier ``k`` (frequency ``f_k = f_c + (k - 26) * 312.5 kHz``, skipping DC) is

``H_k(t) = sum_l b_l exp(-2j pi f_k tau_l) + a(t) exp(-2j pi f_k d(t) / c)``,

with ``d(t)`` the transmitter-hand-receiver path length (its change is the Doppler-like
modulation, shared across subcarriers with a subcarrier-dependent phase) and ``a(t)`` the
reflection strength, stronger near the line of sight. The sample is ``|H_k(t)|`` plus noise,
as a ``192 x 52`` (frame x channel) float32 Sample, ``source="synthetic:csi"``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..sample import SIGNAL_AXES, Sample
from .base import STREAM_SETUP, MetaGrid, SyntheticDataset

SPEED_OF_LIGHT = 299_792_458.0
SUBCARRIER_SPACING_HZ = 312_500.0
#: ARIL's six gestures, in the thesis's order (Sec. 3.4.2).
GESTURES = ("hand circle", "hand up", "hand cross", "hand left", "hand down", "hand right")


def _gesture_path(name: str, s: np.ndarray) -> np.ndarray:
    """Hand displacement in the gesture plane (right, up), unit size, for progress ``s`` in [0, 1]."""
    if name == "hand circle":
        return np.stack([0.5 * np.sin(2 * np.pi * s), 0.5 - 0.5 * np.cos(2 * np.pi * s)], axis=1)
    if name == "hand cross":  # two diagonal strokes: down-left to up-right, then down-right to up-left
        a, b = np.clip(2 * s, 0, 1), np.clip(2 * s - 1, 0, 1)
        return np.stack([np.where(s < 0.5, a - 0.5, 0.5 - b), np.where(s < 0.5, a, b)], axis=1) - [0, 0.5]
    direction = {"hand up": (0, 1), "hand down": (0, -1), "hand left": (-1, 0), "hand right": (1, 0)}[name]
    return s[:, None] * np.asarray(direction, dtype=float)


@dataclass(frozen=True)
class CSISpec:
    grid: MetaGrid
    name: str = "synthetic-aril"
    n_subcarriers: int = 52
    n_frames: int = 192
    carrier_hz: float = 5.32e9
    n_static_paths: int = 6
    noise_std: float = 0.02  # relative to the mean amplitude
    gestures: tuple[str, ...] = GESTURES

    def __post_init__(self):
        if self.grid.n_classes > len(self.gestures):
            raise ValueError(f"{self.grid.n_classes} classes but {len(self.gestures)} gestures")


class SyntheticCSIDataset(SyntheticDataset):
    """Lazy ARIL-like CSI amplitude dataset; ``ds[i]`` depends only on ``(seed, i)``."""

    modality = "csi"

    def __init__(self, spec: CSISpec, seed: int = 0):
        names = [f"synthetic {g}" for g in spec.gestures[: spec.grid.n_classes]]
        super().__init__(spec.grid, seed, spec.name, names)
        self.spec = spec
        k = np.arange(spec.n_subcarriers) - spec.n_subcarriers // 2
        k = np.where(k >= 0, k + 1, k)  # skip the DC subcarrier
        self.freqs = spec.carrier_hz + k * SUBCARRIER_SPACING_HZ
        self._locations: dict[int, tuple] = {}

    def location(self, setup: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
        """(tx, rx, static channel per subcarrier, the person's heading) of a location."""
        if setup not in self._locations:
            r = np.random.default_rng([self.seed, STREAM_SETUP, setup])
            tx = np.array([r.uniform(-2.5, -1.0), r.uniform(0.8, 1.5), r.uniform(-1.0, 1.0)])
            rx = np.array([r.uniform(1.0, 2.5), r.uniform(0.8, 1.5), r.uniform(-1.0, 1.0)])
            los = np.linalg.norm(rx - tx)
            delays = (los + np.concatenate([[0.0], r.uniform(0.5, 12.0, self.spec.n_static_paths - 1)])) / SPEED_OF_LIGHT
            gains = np.concatenate([[1.0], r.uniform(0.1, 0.6, self.spec.n_static_paths - 1)]) \
                * np.exp(2j * np.pi * r.random(self.spec.n_static_paths))
            static = (gains * np.exp(-2j * np.pi * np.outer(self.freqs, delays))).sum(axis=1)
            facing = r.choice([-1.0, 1.0]) * r.uniform(np.radians(30), np.radians(60))
            self._locations[setup] = (tx, rx, static, facing)
        return self._locations[setup]

    def _make(self, i: int, cells: dict) -> Sample:
        spec, r = self.spec, self.rng(i)
        tx, rx, static, facing = self.location(cells["setup"])
        t = np.linspace(0.0, 1.0, spec.n_frames)
        start, length = r.uniform(0.05, 0.25), r.uniform(0.5, 0.7)
        # asymmetric speed profile (quick start, slow finish), so "up" is not "down" played backwards
        s = np.clip((t - start) / length, 0.0, 1.0) ** r.uniform(0.55, 0.8)
        size = r.uniform(0.3, 0.5)
        person = np.array([r.uniform(-0.5, 0.5), 0.0, r.uniform(0.5, 1.5)])  # in front of the tx-rx line
        # the person faces the receiver side at an angle, so strokes change the path length
        heading = facing + r.normal(0, np.radians(10))
        right = np.array([np.cos(heading), 0.0, np.sin(heading)])
        path = _gesture_path(spec.gestures[cells["label"]], s) * size
        hand = person + np.array([0.0, 1.1, 0.0]) + path[:, :1] * right + path[:, 1:] * np.array([0.0, 1.0, 0.0])
        hand = hand + 0.01 * np.cumsum(r.standard_normal((spec.n_frames, 3)), axis=0) / np.sqrt(spec.n_frames)
        d = np.linalg.norm(hand - tx, axis=1) + np.linalg.norm(hand - rx, axis=1)
        los = np.linalg.norm(rx - tx)
        # the hand reflects more the more of the palm faces the link: up and right raise it
        exposure = 1.0 + 0.7 * np.tanh(3.0 * (path @ np.array([0.45, 0.9])))
        strength = r.uniform(0.2, 0.4) * exposure * np.exp(-(d - los) / 1.5)  # weaker the longer the detour
        body = r.uniform(0.1, 0.3) * np.exp(-2j * np.pi * np.outer(np.full(spec.n_frames, 2 * person[2]), self.freqs)
                                            / SPEED_OF_LIGHT)  # the still body: one more static-ish path
        dynamic = strength[:, None] * np.exp(-2j * np.pi * np.outer(d, self.freqs) / SPEED_OF_LIGHT)
        amp = np.abs(static[None, :] + body + dynamic)
        amp *= r.uniform(0.8, 1.25)  # automatic gain control differs between captures
        amp += spec.noise_std * amp.mean() * r.standard_normal(amp.shape)
        return Sample(data=amp.astype(np.float32), axes=SIGNAL_AXES, modality="csi", label=cells["label"],
                      label_name=self.class_names[cells["label"]], dataset=self.name, setup=cells["setup"],
                      replication=cells["replication"], source="synthetic:csi",
                      channel_names=tuple(f"subcarrier_{k:02d}" for k in range(spec.n_subcarriers)),
                      extra={"name": f"loc{cells['setup']:02d}_g{cells['label'] + 1}_r{cells['replication']:02d}",
                             "split": cells["split"]})
