"""Chapter 7 diagnostic: what Table 7.3's GT rows (0.024-0.036 m mean) measure.

Notebook 06 imitates the ground-truth hand with the published baseline's mechanism, one PyBullet IK
call per frame from the current joints (``ik="single_call"``, ``thesis_lib/sim/imitation.py``), and
its TIAGo GT rows score 0.0018-0.0024 m on four of the five sequences, an order below the thesis.
This script tests four candidate causes on the real example sequences, TIAGo only, and prints one
JSON line per sequence (mean, max and RMSE of the translation error, m, no alignment, as Table
7.3). Notebook 06's table ``table_7_3_clocks`` keeps the one that reproduces the thesis.

    python scripts/probe_simitate_gt.py [--what ik placement clock lag] [--lags 0 4 8 12 16]

- ``ik``: the IK call's null-space settings. The library passes the robot's rest pose and its true
  joint ranges; the published TIAGo config passes rest pose 0 and ``jointRanges`` 10 (torso 1.9).
  Both under notebook 06's placement; ``none`` drops limits, ranges and rest pose altogether.
- ``placement``: the published config's base pose instead of our placement rule: base at
  (0, -0.7, 0) of the mocap world, turned by the config's quaternion (yaw ~92.5 deg), torso limited to
  0.1-0.3 m, the published IK settings. The config is for ``tiago_dual.urdf``'s left arm; PyBullet
  cannot read that model's link states here (129 links: ``getLinkState failed``), so the single-arm
  TIAGo of notebook 06 stands in.
- ``clock``: notebook 06's single-call end effector (stamped, like the hand it follows, with the
  message headers) scored against the hand on the CSV's other clock, ``%time``, when each message
  was recorded (``receive_stamps`` of ``read_tf_csv``).
- ``lag``: the same end effector with its stamps shifted by ``k`` median hand-frame spacings
  (10.2 ms), the sensitivity to any clock offset.

Measured at the commit that adds it (2-core AMD EPYC, one thread; circle / heart / rect / triangle /
zickzack; thesis TIAGo GT mean 0.034 / 0.027 / 0.028 / 0.024 / 0.036, Sawyer 0.030 / 0.030 / 0.026 /
0.025 / 0.035):
- ik: library settings 0.048 / 0.0018 / 0.0023 / 0.0019 / 0.0019 (notebook 06's rows); published
  settings 0.024 / 0.0068 / 0.0020 / 0.0025 / 0.0018; none 0.043 / 0.016 / 0.017 / 0.0093 / 0.0099.
  Whatever the null-space settings, a warm-started single call follows a reachable hand within a few
  mm (the circle's top is partly out of TIAGo's reach under our placement): the IK does not make
  the thesis's 3 cm.
- placement: 0.076 / 0.012 / 0.0062 / 0.0027 / 0.0014: the published base pose does not either, and
  its errors vary by a factor of 50 between sequences where the thesis's lie within 0.024-0.036.
- The thesis's Sawyer GT rows equal its TIAGo ones within 4 mm on every sequence, though the arms
  differ in reach and kinematics: the error does not come from the robot.
- clock: the two clocks differ by 79 / 83 / 80 / 82 / 85 ms (median, recording after header), and
  against the hand on the recording clock the same end effector scores 0.064 / 0.027 / 0.025 / 0.022 /
  0.036, max 0.51 / 0.094 / 0.086 / 0.097 / 0.098 (thesis 0.108 / 0.083 / 0.139 / 0.112 / 0.098): the
  thesis's means within 3 mm on the four sequences the arm reaches. Notebook 06's table holds the
  same for the Panda beside the thesis's Sawyer, and for the KP rows.
- lag: 8 spacings (82 ms) give 0.067 / 0.027 / 0.026 / 0.023 / 0.035 and 12 (122 ms) 0.077 / 0.041 /
  0.039 / 0.033 / 0.051: the means grow by ~3 mm per 10 ms, so the thesis's values pin the offset
  near the two clocks' 80 ms (the maxima here include the first frames, which the clock's association
  drops).
The published evaluation (``eval_ate.py``) and the files it read are not public, so the recording
clock is the mechanism that reproduces the thesis's numbers, not a documented one.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
import pybullet as pb

from thesis_lib.config import data_root
from thesis_lib.data.simitate import load_examples
from thesis_lib.metrics.trajectory import Trajectory, evaluate
from thesis_lib.sim.imitation import clamp_to_reach, imitate, place_robot, single_ik_call
from thesis_lib.sim.robots import Robot, tiago_spec
from thesis_lib.sim.scene import direct_client

# The published TIAGo config (configs/config_tiago*.yaml of the Simitate repository): base pose in
# the mocap world and the torso's limits; its IK passes rest pose 0 and joint ranges 10 (torso 1.9).
PUBLISHED_BASE = (0.0, -0.7, 0.0)
PUBLISHED_QUATERNION = (0.000354607015924, 0.000618012458393, 0.722125656896, 0.691761539815)
PUBLISHED_TORSO = (0.1, 0.3)


def ik_call(robot: Robot, target: np.ndarray, settings: str) -> None:
    """The library's one IK call (``single_ik_call``) with the ``settings``' null space."""
    if settings == "library":
        single_ik_call(robot, target)
    elif settings == "published":
        mov = robot.movable
        ranges = np.full(len(mov), 10.0)
        ranges[mov.index(robot.joint_index["torso_lift_joint"])] = 1.9
        single_ik_call(robot, target, rest_poses=np.zeros(len(mov)), joint_ranges=ranges)
    else:
        single_ik_call(robot, target, null_space=False)


def follow(robot: Robot, targets: np.ndarray, settings: str) -> np.ndarray:
    """End-effector positions after one IK call per target, warm-started from the previous frame."""
    robot.set_joints(robot.rest)
    out = np.zeros((len(targets), 3))
    for k, t in enumerate(targets):
        ik_call(robot, t, settings)
        out[k] = robot.ee_pose()[:3, 3]
    return out


def error(seq, ee: np.ndarray, max_dt: float, offset: float = 0.0, gt_stamps: np.ndarray | None = None) -> dict:
    """Table 7.3's statistics of the end effector against the hand (m, no alignment); the hand on
    ``gt_stamps`` if given (another clock), else on its header stamps, as the end effector."""
    stamps = seq.hand.extra["stamps"]
    gt = Trajectory.from_positions(stamps if gt_stamps is None else gt_stamps, seq.hand.data[:, :3], name="hand")
    est = Trajectory.from_positions(stamps + offset, ee, name="end effector")
    t = evaluate(gt, est, alignment="none", max_dt=max_dt, metrics=("ape",))["ape"]["translation"]
    return {k: round(float(t[k]), 4) for k in ("mean", "max", "rmse")}


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                 epilog="The measured numbers are in this file's docstring.")
    ap.add_argument("--what", nargs="+", default=["ik", "placement", "clock", "lag"],
                    choices=["ik", "placement", "clock", "lag"], help="which causes to test (default: all four)")
    ap.add_argument("--lags", type=int, nargs="+", default=[0, 4, 8, 12, 16],
                    help="stamp offsets for --what lag, in median hand-frame spacings (10.2 ms on the examples; default: 0 4 8 12 16)")
    ap.add_argument("--max-dt", type=float, default=0.02, help="association tolerance in s (notebook 06's 0.02)")
    ap.add_argument("--rho", type=float, default=0.6, help="placement: notebook 06's preferred reach fraction")
    ap.add_argument("--data-root", type=Path, default=None, help="default: $THESIS_DATA_ROOT or ../shared/data")
    args = ap.parse_args(argv)
    folder = (args.data_root or data_root()) / "simitate" / "examples"
    loaded = load_examples(folder, on_error="skip")
    for path, message in loaded.skipped:
        print(json.dumps({"skipped": str(path), "why": message}))
    for seq in loaded.samples:
        line = {"sequence": seq.motion}
        with direct_client() as client:
            robot = Robot(client, tiago_spec())
            placement = place_robot(robot, seq.camera_pose, seq.estimate.data, args.rho)
            targets, _ = clamp_to_reach(seq.hand.data[:, :3], placement.shoulder, placement.reach)
            if "ik" in args.what:
                line["ik"] = {s: error(seq, follow(robot, targets, s), args.max_dt) for s in ("library", "published", "none")}
            if "lag" in args.what or "clock" in args.what:
                im = imitate(robot, seq.hand.extra["stamps"], seq.hand.data[:, :3], placement, ik="single_call")
                if len(im.stamps) != len(seq.hand.data):
                    raise SystemExit(f"{seq.name}: {len(seq.hand.data) - len(im.stamps)} hand poses not imitated")
                frame = float(np.median(np.diff(seq.hand.extra["stamps"])))
                line["frame_s"] = round(frame, 4)
                if "clock" in args.what:
                    recv = seq.hand.extra["receive_stamps"]  # the CSV's %time, in header-stamp order
                    line["clock_offset_s"] = round(float(np.median(recv - seq.hand.extra["stamps"])), 4)
                    line["clock"] = error(seq, im.ee_positions, args.max_dt, gt_stamps=recv)
                if "lag" in args.what:
                    line["lag"] = {k: error(seq, im.ee_positions, args.max_dt, k * frame) for k in args.lags}
        if "placement" in args.what:
            with direct_client() as client:
                robot = Robot(client, tiago_spec())
                pb.resetBasePositionAndOrientation(robot.body, list(PUBLISHED_BASE), list(PUBLISHED_QUATERNION),
                                                  physicsClientId=client)
                j = robot.joint_index["torso_lift_joint"]
                robot.lower[j], robot.upper[j] = max(robot.lower[j], PUBLISHED_TORSO[0]), min(robot.upper[j], PUBLISHED_TORSO[1])
                robot.rest[j] = PUBLISHED_TORSO[0]
                line["placement"] = error(seq, follow(robot, seq.hand.data[:, :3], "published"), args.max_dt)
        print(json.dumps(line), flush=True)


if __name__ == "__main__":
    main()
