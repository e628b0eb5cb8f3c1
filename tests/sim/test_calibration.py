"""Calibration recovers a known camera from synthetic views (Sec. 7.3.3)."""

import cv2
import numpy as np
import pytest

from thesis_lib.sim import calibration as C

K_TRUE = np.array([[536.0, 0, 318.5], [0, 538.0, 242.0], [0, 0, 1]])
DIST_TRUE = np.array([0.08, -0.15, 0.0, 0.0, 0.0])
SIZE = (640, 480)


def views(rng, n=12):
    out = []
    for _ in range(n):
        rvec = rng.uniform(-0.45, 0.45, 3)
        centre = C.chessboard_points().mean(axis=0)
        R, _ = cv2.Rodrigues(rvec)
        t = np.array([rng.uniform(-0.05, 0.05), rng.uniform(-0.04, 0.04), rng.uniform(0.35, 0.55)]) - R @ centre
        out.append((rvec, t))
    return out


def test_detect_corners_on_rendered_view_matches_projection():
    rvec, tvec = np.array([0.2, -0.1, 0.05]), np.array([-0.06, -0.04, 0.4])
    img = C.render_chessboard(K_TRUE, rvec, tvec, SIZE)
    corners = C.detect_corners(img)
    proj, _ = cv2.projectPoints(C.chessboard_points(), rvec, tvec, K_TRUE, None)
    proj = proj.reshape(-1, 2)
    # OpenCV may report the grid from either end; compare as point sets
    d = np.linalg.norm(corners[:, None] - proj[None], axis=2).min(axis=1)
    assert corners.shape == (35, 2) and d.max() < 0.4 and d.mean() < 0.25  # px
    assert C.detect_corners(np.full((480, 640), 200, np.uint8)) is None


def test_zhang_intrinsics_recovered():
    rng = np.random.default_rng(0)
    imgs = [C.render_chessboard(K_TRUE, r, t, SIZE, dist=DIST_TRUE, noise=2.0, seed=i)
            for i, (r, t) in enumerate(views(rng))]
    intr = C.calibrate_intrinsics(imgs)
    assert intr.n_views >= 10 and intr.rms_px < 0.3
    np.testing.assert_allclose(intr.K[[0, 1], [0, 1]], K_TRUE[[0, 1], [0, 1]], rtol=0.01)  # focal lengths
    np.testing.assert_allclose(intr.K[:2, 2], K_TRUE[:2, 2], atol=3.0)  # principal point, px
    assert abs(intr.dist[0] - DIST_TRUE[0]) < 0.03


def test_pnp_lm_extrinsics_recovered():
    """Checkerboard centres seen by mocap (world) and camera (pixels), 0.5 px noise."""
    rng = np.random.default_rng(1)
    R_true, _ = cv2.Rodrigues(np.array([1.6, 0.2, -0.3]))
    t_true = np.array([0.3, 1.2, 2.0])
    # centres spread in front of the camera, 1-3 m away
    cam_pts = np.column_stack([rng.uniform(-0.8, 0.8, 40), rng.uniform(-0.6, 0.6, 40), rng.uniform(1, 3, 40)])
    world = (cam_pts - t_true) @ R_true  # R^T (p - t)
    image, _ = cv2.projectPoints(world, cv2.Rodrigues(R_true)[0], t_true, K_TRUE, None)
    image = image.reshape(-1, 2) + rng.normal(0, 0.5, (40, 2))
    ext = C.calibrate_extrinsics(world, image, K_TRUE)
    angle = np.linalg.norm(cv2.Rodrigues(ext.R @ R_true.T)[0])
    assert np.degrees(angle) < 0.3
    assert np.linalg.norm(ext.t - t_true) < 0.02
    assert 0.3 < ext.rms_px < 0.8  # the noise level, not more
    np.testing.assert_allclose(ext.T_world_cam @ ext.T_cam_world, np.eye(4), atol=1e-12)
    # LM refinement never increases the re-projection error of the EPnP start
    ok, rv, tv = cv2.solvePnP(world, image, K_TRUE, None, flags=cv2.SOLVEPNP_EPNP)
    start = C.reprojection_errors(world, image, cv2.Rodrigues(rv)[0], tv.reshape(3), K_TRUE)
    assert ext.rms_px <= np.sqrt(np.mean(start**2)) + 1e-12


def test_rigid_body_offset():
    body = np.eye(4); body[:3, 3] = [1, 2, 3]
    optical = body.copy(); optical[:3, 3] += [0.08, 0.07, -0.01]
    np.testing.assert_allclose(C.rigid_body_to_optical(body, optical)[:3, 3], [0.08, 0.07, -0.01])
    with pytest.raises(ValueError):
        C.calibrate_extrinsics(np.zeros((3, 3)), np.zeros((3, 2)), K_TRUE)
