"""Small inputs of every modality for the representation tests (no real data needed)."""

import numpy as np

from thesis_lib.data.sample import SIGNAL_AXES, SKELETON_AXES, Sample


def walk(shape, seed=0, scale=0.05):
    return np.cumsum(np.random.default_rng(seed).normal(scale=scale, size=shape), axis=-3 if len(shape) == 4 else 0)


def ntu_skeleton(frames=100, persons=2, seed=0, label=3):
    x = np.cumsum(np.random.default_rng(seed).normal(scale=0.02, size=(persons, frames, 25, 3)), axis=1)
    x += np.random.default_rng(seed + 1).normal(scale=0.3, size=(persons, 1, 25, 3))
    return Sample(x, SKELETON_AXES, "skeleton", label=label, layout="ntu25", subject=1, setup=2, camera=3,
                  replication=1, extra={"name": f"ntu{seed}"})


def signals(modality, frames=120, channels=6, seed=0):
    x = np.cumsum(np.random.default_rng(seed).normal(size=(frames, channels)), axis=0)
    return Sample(x, SIGNAL_AXES, modality, label=1, extra={"name": f"{modality}{seed}"})


def imu(seed=0):
    return signals("inertial", 160, 6, seed)


def csi(seed=0):
    return signals("csi", 192, 52, seed)


def mocap(seed=0):
    return signals("mocap", 300, 3, seed)
