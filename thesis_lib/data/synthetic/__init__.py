"""SYNTHETIC data: the embedded default where a real dataset is absent.

Everything here is *generated*, never recorded. It mirrors the structure of the thesis's
datasets (shapes, axes, layouts, rates, metadata, protocol fields) so that every reader-facing
piece of the project (representations, models, protocols, notebooks) runs without the real
files; a number computed on it is never a reproduction of the thesis. Every sample says so:
``Sample.source == "synthetic:<generator>"`` (so ``Sample.is_synthetic`` is True) and
``Sample.dataset == "synthetic-<name>"``; class names start with ``"synthetic "``.

Generators (each a lazy, indexable, iterable dataset; item ``i`` depends only on ``(seed, i)``):

* :class:`SyntheticSkeletonDataset` - a kinematic human (NTU 25-joint or Kinect-v1 20-joint
  layout, anthropometric bone lengths scaled by the subject's height) animated by class-specific
  joint-angle programs, with per-subject body size, speed, amplitude, handedness and noise,
  per-setup/camera view, one or two persons; metres in a Kinect-like camera frame
  (:mod:`.skeleton`, :mod:`.kinematics`, :mod:`.motions`);
* :class:`SyntheticInertialDataset` - accelerometer (g, with gravity) and gyroscope (deg/s) of a
  sensor riding the forearm or thigh of the same performances, at its own rate; and
  :class:`SyntheticMultimodalDataset`, both modalities of index ``i`` at once (:mod:`.inertial`);
* :class:`SyntheticCSIDataset` - 52-subcarrier Wi-Fi CSI amplitudes of six hand gestures (:mod:`.csi`);
* :class:`SyntheticMocapDataset` - 120 Hz hand and object trajectories of manipulation scripts (:mod:`.mocap`);
* :func:`simitate_sequence` - a Simitate basic-motion demonstration: hand path and noisy keypoint
  estimates with depth outliers (:mod:`.demonstration`);
* :class:`SyntheticUntrimmedDataset` - long two-person sequences with (label, start, end,
  confidence) segments (:mod:`.untrimmed`).

:func:`preset` builds the stand-in for a named dataset at any scale::

    ds = preset("ntu120", scale=0.01)          # 1,145 samples, all 120 classes
    s = ds[0]                                  # Sample, 2 x T x 25 x 3, s.is_synthetic
    train = np.flatnonzero(np.isin(ds.meta["subject"], NTU120_TRAIN_SUBJECTS))
    pair = preset("utd_mhad")[5]               # {"skeleton": Sample, "inertial": Sample}

Generation speed (one core, numpy): see ``tests/data/test_synthetic.py::test_generation_speed``.
"""

from .base import MetaGrid, SyntheticDataset
from .demonstration import simitate_sequence
from .csi import GESTURES, CSISpec, SyntheticCSIDataset
from .inertial import (CHANNELS as INERTIAL_CHANNELS, SITES, SyntheticInertialDataset, SyntheticMultimodalDataset,
                       inertial_from_trajectory)
from .kinematics import body_offsets, forward_kinematics, layout_joint_indices
from .mocap import CHANNELS as MOCAP_CHANNELS, MocapSpec, SyntheticMocapDataset
from .motions import DOFS, FAMILIES, ClassMotion, Program, class_table, make_class
from .presets import PRESETS, preset
from .skeleton import Performance, SkeletonSpec, Subject, SyntheticSkeletonDataset, View
from .untrimmed import SyntheticUntrimmedDataset, UntrimmedSpec

__all__ = [
    "simitate_sequence",
    "MetaGrid", "SyntheticDataset", "SkeletonSpec", "SyntheticSkeletonDataset", "Subject", "View", "Performance",
    "SyntheticInertialDataset", "SyntheticMultimodalDataset", "inertial_from_trajectory", "INERTIAL_CHANNELS", "SITES",
    "CSISpec", "SyntheticCSIDataset", "GESTURES", "MocapSpec", "SyntheticMocapDataset", "MOCAP_CHANNELS",
    "UntrimmedSpec", "SyntheticUntrimmedDataset", "DOFS", "FAMILIES", "ClassMotion", "Program", "class_table",
    "make_class", "body_offsets", "forward_kinematics", "layout_joint_indices", "PRESETS", "preset",
]
