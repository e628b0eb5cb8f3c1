"""SYNTHETIC body-worn IMU signals derived from the synthetic skeleton's motion.

The sensor is a rigid frame attached to a body segment: the forearm at the wrist (``wrist_right``,
``wrist_left``), the thigh half-way to the knee (``thigh_right``, ``thigh_left``) or the pelvis
(``hip``). Its axes coincide with the body axes (x right, y up, z back) when the segment hangs in
the rest pose, and rotate with the segment. :func:`inertial_from_trajectory` gives

* accelerometer: the specific force ``R^T (d^2p/dt^2 + g e_y) / g`` in the sensor frame, in g
  (a sensor at rest reads 1 g, pointing up);
* gyroscope: the angular velocity of the sensor frame, in the sensor frame, in deg/s,
  ``omega = log(R_k^T R_{k+1}) / dt`` averaged with the backward increment.

The motion is a continuous function of time (:mod:`.motions`), so the IMU is rendered at its own
rate (50 Hz for UTD-MHAD-like data against the skeleton's 30 Hz) over the same duration,
differentiated at an internal rate of at least 100 Hz and block-averaged down (anti-aliasing),
then white noise and a per-sample bias are added. Item ``i`` of :class:`SyntheticInertialDataset`
is the same performance as item ``i`` of its skeleton dataset; :class:`SyntheticMultimodalDataset`
returns both at once. Generated data, never a recording (``source="synthetic:inertial"``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
from scipy.spatial.transform import Rotation

from ..layouts import NTU25
from ..sample import SIGNAL_AXES, Sample
from .base import STREAM_NOISE, STREAM_SENSOR, SyntheticDataset
from .kinematics import slot_of
from .skeleton import Performance, SyntheticSkeletonDataset, render_person

GRAVITY = 9.80665  # m/s^2
CHANNELS = ("acc_x", "acc_y", "acc_z", "gyro_x", "gyro_y", "gyro_z")
#: site -> (joints whose mean is the sensor position, joint whose frame the sensor rides)
SITES = {
    "wrist_right": (("wrist_right",), "elbow_right"),
    "wrist_left": (("wrist_left",), "elbow_left"),
    "thigh_right": (("hip_right", "knee_right"), "hip_right"),
    "thigh_left": (("hip_left", "knee_left"), "hip_left"),
    "hip": (("spine_base",), "spine_base"),
}
MIN_INTERNAL_RATE_HZ = 100.0


def inertial_from_trajectory(positions: np.ndarray, rotations: np.ndarray, rate_hz: float) -> tuple[np.ndarray, np.ndarray]:
    """Ideal accelerometer (g) and gyroscope (deg/s) readings, each (T, 3), in the sensor frame.

    ``positions`` (T, 3) sensor position in a world frame with ``y`` up (metres); ``rotations``
    (T, 3, 3) sensor-to-world rotation matrices; uniform sampling at ``rate_hz``; T >= 3.
    """
    dt = 1.0 / rate_hz
    acc_world = np.gradient(np.gradient(positions, dt, axis=0, edge_order=2), dt, axis=0, edge_order=2)
    specific_force = acc_world + np.array([0.0, GRAVITY, 0.0])
    acc = np.einsum("tba,tb->ta", rotations, specific_force) / GRAVITY
    # body-frame rotation increments; the axis of R_k^T R_{k+1} reads the same in frames k and k+1
    step = Rotation.from_matrix(np.einsum("tba,tbc->tac", rotations[:-1], rotations[1:])).as_rotvec() / dt
    gyro = np.empty_like(positions)
    gyro[0], gyro[-1] = step[0], step[-1]
    gyro[1:-1] = 0.5 * (step[:-1] + step[1:])
    return acc, np.degrees(gyro)


def _block_mean(x: np.ndarray, k: int) -> np.ndarray:
    return x.reshape(-1, k, x.shape[-1]).mean(axis=1) if k > 1 else x


class SyntheticInertialDataset(SyntheticDataset):
    """IMU samples (T x 6: acc xyz in g, gyro xyz in deg/s) of the performances of ``skeleton``.

    ``site`` fixes the sensor site for every class; ``None`` takes each class's own (wrist for arm
    classes, right thigh for leg classes, like UTD-MHAD). ``acc_noise_g``/``gyro_noise_dps`` are
    white-noise standard deviations, ``acc_bias_g``/``gyro_bias_dps`` those of a per-sample bias;
    readings saturate at ``acc_range_g`` and ``gyro_range_dps`` (+-8 g, +-1000 deg/s: a typical
    wearable IMU's full scale).
    """

    modality = "inertial"

    def __init__(self, skeleton: SyntheticSkeletonDataset, rate_hz: float = 50.0, site: str | None = None,
                 acc_noise_g: float = 0.01, gyro_noise_dps: float = 0.5, acc_bias_g: float = 0.01,
                 gyro_bias_dps: float = 1.0, acc_range_g: float = 8.0, gyro_range_dps: float = 1000.0,
                 name: str | None = None):
        if site is not None and site not in SITES:
            raise ValueError(f"unknown sensor site {site!r}; known: {sorted(SITES)}")
        super().__init__(skeleton.grid, skeleton.seed, name or skeleton.name, skeleton.class_names)
        self.skeleton = skeleton
        self.rate_hz = float(rate_hz)
        self.site = site
        self.noise = (acc_noise_g, gyro_noise_dps, acc_bias_g, gyro_bias_dps)
        self.acc_range_g, self.gyro_range_dps = acc_range_g, gyro_range_dps

    def site_of(self, label: int, perf: Performance | None = None) -> str:
        """The sensor site: the dataset's, else the class's (on the other side where the subject
        performs the class mirrored, i.e. left-handed)."""
        if self.site is not None:
            return self.site
        site = self.skeleton.classes[label].sensor_site
        if perf is not None and perf.extra.get("mirrored"):
            site = site.replace("_right", "_tmp").replace("_left", "_right").replace("_tmp", "_left")
        return site

    def render(self, perf: Performance, site: str, r: np.random.Generator | None = None) -> np.ndarray:
        """(T, 6) float32 readings of the first person's sensor over the performance."""
        k = max(1, math.ceil(MIN_INTERNAL_RATE_HZ / self.rate_hz))
        n_out = int(round(perf.duration_s * self.rate_hz)) + 1
        t = np.arange(n_out * k) / (self.rate_hz * k)
        u = t / perf.duration_s  # may pass 1 by a fraction of a sample: the motion extends smoothly
        pos, slots = render_person(perf.persons[0], u)
        joints, frame = SITES[site]
        p = pos[:, [NTU25.index(j) for j in joints]].mean(axis=1)
        acc, gyro = inertial_from_trajectory(p, slots[:, slot_of(frame)], self.rate_hz * k)
        out = _block_mean(np.concatenate([acc, gyro], axis=1), k)
        if r is not None:
            acc_n, gyro_n, acc_b, gyro_b = self.noise
            scale = np.array([acc_n] * 3 + [gyro_n] * 3)
            bias = np.array([acc_b] * 3 + [gyro_b] * 3)
            out = out + bias * r.standard_normal(6) + scale * r.standard_normal(out.shape)
        limit = np.array([self.acc_range_g] * 3 + [self.gyro_range_dps] * 3)
        return np.clip(out, -limit, limit).astype(np.float32)  # a real sensor saturates

    def _make(self, i: int, cells: dict) -> Sample:
        perf = self.skeleton._realise(i, cells)
        site = self.site_of(cells["label"], perf)
        return self._sample(self.render(perf, site, self.rng(i, STREAM_SENSOR)), cells, site)

    def _sample(self, data: np.ndarray, cells: dict, site: str) -> Sample:
        label = cells["label"]
        name = self.skeleton.spec.name_format.format(action=label + 1, **cells)
        return Sample(
            data=data, axes=SIGNAL_AXES, modality="inertial", label=label, label_name=self.class_names[label],
            dataset=self.name, subject=cells["subject"], setup=cells["setup"], camera=cells["camera"],
            replication=cells["replication"], rate_hz=self.rate_hz, source="synthetic:inertial", channel_names=CHANNELS,
            extra={"name": name, "split": cells["split"], "sensor_site": site, "sensor_position": site.split("_")[0]})


class SyntheticMultimodalDataset(SyntheticDataset):
    """Paired modalities of one performance: item ``i`` is ``{"skeleton": Sample, "inertial": Sample}``.

    ``.modalities[name]`` (also ``.skeleton``, ``.inertial``) are the single-modality datasets
    with the same index meaning, e.g. for training on one modality and testing on the other.
    """

    modality = "multimodal"

    def __init__(self, skeleton: SyntheticSkeletonDataset, inertial: SyntheticInertialDataset):
        if inertial.skeleton is not skeleton:
            raise ValueError("the inertial dataset must be derived from this skeleton dataset")
        super().__init__(skeleton.grid, skeleton.seed, skeleton.name, skeleton.class_names)
        self.skeleton, self.inertial = skeleton, inertial
        self.modalities: Mapping[str, SyntheticDataset] = {"skeleton": skeleton, "inertial": inertial}

    def _make(self, i: int, cells: dict) -> dict[str, Sample]:
        perf = self.skeleton._realise(i, cells)  # realised once, rendered at both rates
        skl = self.skeleton._sample(self.skeleton.render(perf, self.skeleton.rng(i, STREAM_NOISE)), perf, cells)
        site = self.inertial.site_of(cells["label"], perf)
        imu = self.inertial._sample(self.inertial.render(perf, site, self.inertial.rng(i, STREAM_SENSOR)), cells, site)
        return {"skeleton": skl, "inertial": imu}
