"""SYNTHETIC Simitate basic-motion demonstrations (Chapter 7 stand-in).

A generated hand path in the geometry of the real recordings, with keypoint estimates that have
the real baseline's failure modes (noise, depth outliers along the viewing ray), packed as a
:class:`thesis_lib.data.simitate.SimitateSequence` so the Table 7.3 pipeline runs without the data.
"""

from __future__ import annotations

import numpy as np

from .. import simitate as S
from ..sample import SIGNAL_AXES, Sample


def simitate_sequence(motion: str = "heart", seed: int = 0, rate_hz: float = 120.0, kp_rate_hz: float = 30.0,
                       duration_s: float = 6.8, kp_noise_m: float = 0.02, outlier_fraction: float = 0.03) -> S.SimitateSequence:
    """A generated basic motion in the geometry of the real recordings (camera ~1.3 m in front
    of the demonstrator, hand ~1.2 m high): a hand path at ``rate_hz``, and keypoint estimates at
    ``kp_rate_hz`` with Gaussian noise and depth outliers pushed away along the viewing ray.
    ``source`` is ``"synthetic:simitate"``; every result computed on it is synthetic."""
    rng = np.random.default_rng(seed)
    t = np.arange(0, duration_s, 1 / rate_hz)
    s = 2 * np.pi * t / duration_s
    if motion == "heart":
        x, z = 16 * np.sin(s) ** 3, 13 * np.cos(s) - 5 * np.cos(2 * s) - 2 * np.cos(3 * s) - np.cos(4 * s)
        x, z = 0.012 * x, 0.012 * z
    else:  # a circle for anything else
        x, z = 0.2 * np.cos(s), 0.2 * np.sin(s)
    hand_xyz = np.column_stack([-0.3 + x, -0.16 + 0.02 * np.sin(3 * s), 1.19 + z])
    stamps_ns = (1_535_000_000_000_000_000 + np.round(t * 1e9)).astype(np.int64)
    quat = np.tile([0.0, 0.0, 0.0, 1.0], (len(t), 1))
    hand = S.trajectory_sample("synthetic:simitate", "world->hand", stamps_ns, np.column_stack([hand_xyz, quat]))
    camera = np.eye(4)
    camera[:3, :3] = [[1, 0, 0], [0, 0, 1], [0, -1, 0]]  # optical z (viewing) along world +y
    camera[:3, 3] = [0.1, -1.33, 1.35]
    kp_t = np.arange(0, duration_s, 1 / kp_rate_hz)
    kp = np.column_stack([np.interp(kp_t, t, hand_xyz[:, k]) for k in range(3)]) + rng.normal(0, kp_noise_m, (len(kp_t), 3))
    out = rng.random(len(kp_t)) < outlier_fraction
    ray = kp[out] - camera[:3, 3]
    kp[out] = camera[:3, 3] + ray * rng.uniform(1.5, 3.0, (out.sum(), 1))
    kp_ns = 1_535_000_000_000_000_000 + kp_t * 1e9
    est = Sample(data=kp, axes=SIGNAL_AXES, modality="mocap", dataset=S.DATASET, source="synthetic:simitate",
                 channel_names=S.POSITION_CHANNELS, rate_hz=kp_rate_hz,
                 extra={"stamps": kp_ns / 1e9, "stamps_ns": kp_ns, "frame": S.WORLD, "name": f"synthetic_{motion}:kp"})
    return S.SimitateSequence(f"synthetic_{motion}", motion, hand, est, camera, {"world->hand": hand})
