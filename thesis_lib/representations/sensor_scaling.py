"""Value scaling of the sensors inside one IMU sample, before it becomes a signal image.

The thesis scales a dense signal image over the whole image "to preserve the relative magnitude of
the signals" (§3.3.2). Inside one IMU sample of UTD-MHAD that range is set by the gyroscope
(deg/s, spans of hundreds), which leaves the accelerometer (g, spans of about one) a sliver of
the colour range: its image rows are nearly constant, though they carry the sensor's orientation
to gravity. ``per_sensor`` maps each sensor to [0, 1] with *one* affine map over all of its
channels, so the relations between a sensor's axes stay; it is not the per-channel normalisation
the thesis rejected.

The sensors are read from the sample's channel names, ``<sensor>_<axis>`` (``acc_x`` ...
``gyro_z``), so nothing here is specific to one dataset. Measured on held-out training subjects
(``scripts/probe_signal_recipe.py --per-sensor``) and on held-out auxiliary classes
(``scripts/probe_one_shot_recipe.py --inertial-scaling per_sensor``); the probes' docstrings hold the
numbers. The min-max map is :func:`.scaling.unit_range`'s, per sensor; it is repeated here rather than
shared, since a change to :mod:`.scaling` would stale Chapter 3's regenerated results.
Kept apart from :mod:`.scaling` (the parts of a fused image), which is a different question.
"""

from __future__ import annotations

import numpy as np

from thesis_lib.data.sample import SIGNAL_AXES, Sample


def sensor_groups(channel_names) -> dict[str, list[int]]:
    """Channel indices by sensor, the prefix before the first ``_`` of each name, in first-seen order."""
    groups: dict[str, list[int]] = {}
    for i, name in enumerate(channel_names):
        sensor, sep, _ = str(name).partition("_")
        if not sep or not sensor:
            raise ValueError(f"channel {i} is named {name!r}: per-sensor scaling needs names <sensor>_<axis>")
        groups.setdefault(sensor, []).append(i)
    return groups


def per_sensor(sample: Sample) -> Sample:
    """``sample`` (T x C signals) with each sensor's channels min-max scaled to [0, 1] together;
    a constant sensor becomes 0."""
    if sample.axes != SIGNAL_AXES:
        raise ValueError(f"per-sensor scaling needs a {SIGNAL_AXES} signal sample, not axes {sample.axes}")
    if sample.channel_names is None:
        raise ValueError(f"per-sensor scaling needs channel names; {sample.name} has none")
    data = np.asarray(sample.data, dtype=np.float32)
    if len(sample.channel_names) != data.shape[1]:
        raise ValueError(f"{sample.name}: {len(sample.channel_names)} channel names for {data.shape[1]} channels")
    out = np.empty_like(data)
    for channels in sensor_groups(sample.channel_names).values():
        part = data[:, channels]
        lo, hi = float(np.nanmin(part)), float(np.nanmax(part))
        out[:, channels] = (part - lo) / (hi - lo) if hi > lo else 0.0
    return sample.with_data(out)


__all__ = ["sensor_groups", "per_sensor"]
