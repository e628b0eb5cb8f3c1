"""The per-sensor scaling ablation shared by the probes (``--per-sensor``): UTD-MHAD's IMU sample
(accelerometer in channels 0-2, gyroscope in 3-5) with each sensor mapped to [0, 1] by one affine
map of its own, so the axes' relations within a sensor stay, instead of the thesis's whole-image range."""
import numpy as np

from thesis_lib.representations.scaling import unit_range

ACCELEROMETER, GYROSCOPE = slice(0, 3), slice(3, 6)


def per_sensor(sample):
    """``sample`` with its accelerometer and gyroscope each scaled to [0, 1]."""
    return sample.with_data(np.concatenate([unit_range(sample.with_data(sample.data[:, part])).data
                                            for part in (ACCELEROMETER, GYROSCOPE)], axis=1))
