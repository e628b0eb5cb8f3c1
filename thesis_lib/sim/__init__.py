"""Simulation side of the Simitate benchmark (thesis Ch. 7, Sec. 7.3.3 and 7.4).

* ``calibration``: camera intrinsics (Zhang) and camera <-> motion-capture extrinsics (PnP + LM);
* ``scene``: a headless PyBullet testbed (floor, table, the recorded camera pose);
* ``robots``: TIAGo (example-robot-data), arms from pybullet_data, a user-supplied Sawyer URDF;
* ``imitation``: the baseline: inverse kinematics along a timestamped trajectory, the reach
  mapping rule, and the place task of the effect metric.

PyBullet runs in DIRECT mode only; the GUI is never used.
"""
