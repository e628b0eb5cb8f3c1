"""Value scaling of an IMU sample's sensors: each sensor (accelerometer, gyroscope) to [0, 1] on its own."""

import numpy as np
import pytest

from thesis_lib.data.sample import SIGNAL_AXES, SKELETON_AXES, Sample
from thesis_lib.representations import render
from thesis_lib.representations.sensor_scaling import per_sensor, sensor_groups

NAMES = ("acc_x", "acc_y", "acc_z", "gyro_x", "gyro_y", "gyro_z")  # UTD-MHAD's inertial channels


def _imu(seed: int = 0, frames: int = 40) -> Sample:
    rng = np.random.default_rng(seed)
    acc = rng.normal(size=(frames, 3)) * [0.1, 0.3, 0.2] + [0.0, -1.0, 0.2]  # g, gravity on y
    gyro = rng.normal(size=(frames, 3)) * [80.0, 200.0, 40.0]  # deg/s
    return Sample(data=np.concatenate([acc, gyro], axis=1).astype(np.float32), axes=SIGNAL_AXES,
                  modality="inertial", channel_names=NAMES)


def test_sensors_are_read_from_the_channel_names():
    assert sensor_groups(NAMES) == {"acc": [0, 1, 2], "gyro": [3, 4, 5]}
    with pytest.raises(ValueError, match="channel 1 is named 'y'"):
        sensor_groups(["acc_x", "y"])


def test_each_sensor_spans_the_unit_range_with_one_affine_map():
    s = _imu()
    out = per_sensor(s).data
    for cols in ([0, 1, 2], [3, 4, 5]):
        part, orig = out[:, cols], s.data[:, cols]
        assert float(part.min()) == 0.0 and float(part.max()) == pytest.approx(1.0)
        # one map per sensor: the ratios of the axes' spreads stay as they were
        np.testing.assert_allclose(np.ptp(part, axis=0) / np.ptp(part), np.ptp(orig, axis=0) / np.ptp(orig), rtol=1e-5)
    assert per_sensor(s).channel_names == NAMES and s.data.shape == out.shape


def test_the_accelerometer_gets_colour_that_whole_image_scaling_leaves_flat():
    s = _imu(1)
    spread = {}
    for name, sample in (("whole", s), ("per_sensor", per_sensor(s))):
        img = render("dense", sample, width=16, dtype="float32")  # one pixel row per 3 signals
        spread[name] = float(np.ptp(img[0]))  # row 0: the accelerometer
    assert spread["whole"] < 0.05 < 0.5 < spread["per_sensor"]


def test_a_constant_sensor_becomes_zero_and_bad_samples_are_refused():
    s = _imu(2)
    flat = s.with_data(np.concatenate([np.full((40, 3), 0.5, np.float32), s.data[:, 3:]], axis=1))
    assert np.all(per_sensor(flat).data[:, :3] == 0.0)
    with pytest.raises(ValueError, match="needs channel names"):
        per_sensor(Sample(data=s.data, axes=SIGNAL_AXES, modality="inertial"))
    with pytest.raises(ValueError, match="2 channel names for 6 channels"):
        per_sensor(s.with_data(s.data, channel_names=("acc_x", "acc_y")))
    with pytest.raises(ValueError, match="signal sample"):
        per_sensor(Sample(data=np.zeros((1, 4, 20, 3), np.float32), axes=SKELETON_AXES, modality="skeleton"))
