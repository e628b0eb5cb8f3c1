"""The reach mapping rule, timestamp-driven imitation and the place task."""

import numpy as np
import pytest

pytest.importorskip("pybullet")

from thesis_lib.sim import imitation as I
from thesis_lib.sim import robots as R
from thesis_lib.sim.scene import direct_client


def test_clamp_to_reach_moves_only_far_points_radially():
    shoulder = np.array([1.0, 0.0, 1.0])
    pts = np.array([[1.2, 0, 1], [3.0, 0, 1], [1, 0, -1.0]])
    out, moved = I.clamp_to_reach(pts, shoulder, 0.5)
    assert moved.tolist() == [False, True, True]
    np.testing.assert_allclose(out[0], pts[0])
    np.testing.assert_allclose(out[1], [1.5, 0, 1])
    np.testing.assert_allclose(out[2], [1, 0, 0.5])


def test_standoff_puts_points_at_the_preferred_distance():
    t = np.linspace(0, 2 * np.pi, 50)
    pts = np.column_stack([np.full_like(t, 2.0), 0.1 * np.cos(t), 0.1 * np.sin(t)])
    d = I.standoff_distance(pts, np.zeros(3), np.array([1.0, 0, 0]), preferred=0.5)
    assert d == pytest.approx(2.0 - np.sqrt(0.5**2 - 0.1**2), abs=1e-3)


def test_robust_inliers_drop_depth_outliers():
    rng = np.random.default_rng(0)
    pts = rng.normal(0, 0.05, (100, 3))
    pts[:5] += [3.0, 0, 0]
    assert not I.robust_inliers(pts)[:5].any() and I.robust_inliers(pts)[5:].mean() > 0.95


def test_hold_index_is_zero_order_hold():
    assert I.hold_index([0.0, 1.0, 2.0], [-0.5, 0.0, 0.5, 1.99, 5.0]).tolist() == [-1, 0, 0, 1, 2]


def test_imitate_follows_timestamps_and_records_end_effector():
    camera = np.eye(4)
    camera[:3, :3] = [[0, 0, 1], [-1, 0, 0], [0, -1, 0]]  # optical z (view) along world x
    camera[:3, 3] = [0, 0, 1.3]
    t = np.linspace(0, 2, 21)
    pts = np.column_stack([np.full_like(t, 1.2), 0.15 * np.cos(np.pi * t), 1.1 + 0.15 * np.sin(np.pi * t)])
    with direct_client() as c:
        robot = R.Robot(c, R.panda_spec())
        pl = I.place_robot(robot, camera, pts)
        assert abs(pl.base_yaw) < 1e-9 and pl.standoff > 0 and pl.pedestal > 0
        control = np.linspace(0, 2, 41)  # twice the input rate: each input held for two steps
        im = I.imitate(robot, t, pts, pl, control_stamps=control, iterations=30)
    np.testing.assert_array_equal(im.stamps, control)
    np.testing.assert_allclose(im.targets[1::2], pts[:20], atol=1e-12)
    assert np.median(im.residuals) < 1e-3
    np.testing.assert_allclose(im.ee_positions, im.targets, atol=im.residuals.max() + 1e-9)


def test_place_task_effect_metric_panda():
    camera = np.eye(4)
    camera[:3, :3] = [[0, 0, 1], [-1, 0, 0], [0, -1, 0]]
    camera[:3, 3] = [0, 0, 1.3]
    r = I.place_task(R.panda_spec(), camera, seed=0, iterations=50)
    assert r["robot"] == "Panda"
    # the object rides with the end effector: its final error is the IK's, small where reachable
    assert r["ape_translation_m"] == pytest.approx(r["place_ik_residual_m"], abs=1e-6)
    assert r["ape_translation_m"] < 0.05 and np.isfinite(r["ape_rotation_rad"])
    assert r["rpe_translation_mean_m"] >= 0


def test_single_call_ik_is_the_published_baselines_larger_residual(real_dataset):
    # Table 7.3's GT rows: the published script made one IK call per frame and never checked the
    # residual; on a real example (40 GT frames of the heart) that leaves mm-level residuals where
    # iterating to convergence reaches ~1e-5 m
    import dataclasses

    from thesis_lib.data import simitate as S

    seqs = S.load_examples(real_dataset("simitate") / "examples").samples
    seq = next(s for s in seqs if s.motion == "heart")
    h, idx = seq.hand, slice(0, 200, 5)
    short = dataclasses.replace(seq, hand=h.with_data(h.data[idx], extra={**h.extra, "stamps": h.extra["stamps"][idx]}))
    with direct_client() as c:
        runs = {ik: I.imitate_sequence(c, R.panda_spec(), short, inputs=("GT",), alignments=("none",), ik=ik)
                for ik in I.IK_MODES}
    conv, single = (runs[ik]["GT"]["imitation"] for ik in ("converged", "single_call"))
    assert runs["single_call"]["ik"] == "single_call" and len(single.residuals) == 40
    assert (single.rounds == 1).all() and conv.rounds.max() > 1
    assert np.median(conv.residuals) < 1e-4
    assert np.median(single.residuals) > 5 * np.median(conv.residuals)
    assert single.residuals.mean() > conv.residuals.mean()
    # the same placement and targets: only the IK differs
    np.testing.assert_array_equal(single.targets, conv.targets)
    ape = {ik: runs[ik]["GT"]["ape"]["none"]["ape"]["translation"]["rmse"] for ik in I.IK_MODES}
    assert ape["single_call"] > ape["converged"]


def test_unknown_ik_mode_is_refused():
    with direct_client() as c:
        robot = R.Robot(c, R.panda_spec())
        pl = I.Placement(np.zeros(3), 0.0, np.zeros(3), 1.0, 0.0, 0.0, 0.0, 1)
        with pytest.raises(ValueError, match="ik must be one of"):
            I.imitate(robot, [0.0], [[0.5, 0.0, 0.5]], pl, ik="two_calls")


def test_single_ik_call_takes_the_null_space_it_is_given():
    # the robot's own rest pose and ranges given explicitly are the default call; another rest pose
    # or no null space at all (the published configs' and PyBullet's plain settings) moves the joints
    target = np.array([0.4, 0.2, 0.5])
    with direct_client() as c:
        robot = R.Robot(c, R.panda_spec())
        mov = robot.movable

        def solve(**kw):
            robot.set_joints(robot.rest)
            return I.single_ik_call(robot, target, **kw)[0]

        default = solve()
        np.testing.assert_array_equal(solve(rest_poses=robot.rest[mov], joint_ranges=robot.upper[mov] - robot.lower[mov]),
                                      default)
        assert not np.allclose(solve(rest_poses=np.zeros(len(mov)), joint_ranges=np.full(len(mov), 10.0)), default)
        assert not np.allclose(solve(null_space=False), default)
