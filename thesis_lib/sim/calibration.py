"""Camera calibration of the Simitate recording setup (thesis Sec. 7.3.3), with OpenCV.

* Intrinsics by Zhang's method (Zhang 2000) from views of a chessboard with 7 x 5 inner
  corners and 20 mm squares: ``cv2.findChessboardCorners`` + ``cornerSubPix``, then
  ``cv2.calibrateCamera`` (closed-form initialisation, then maximum-likelihood refinement of K,
  distortion and the view poses).
* Extrinsics camera <-> motion capture: the checkerboard centre is tracked by the motion-capture
  system (world coordinates) and detected in the image; the camera pose minimising the
  re-projection error ``sum_i |p_img,i - K (R p_cb,i + t)|^2`` is found by PnP and refined by
  Levenberg-Marquardt (``cv2.solvePnPRefineLM``).
* :func:`render_chessboard` draws a view of the board from a known camera, so the tests can
  check that K, R, t are recovered.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

PATTERN = (7, 5)  # inner corners: columns, rows (Sec. 7.3.3)
SQUARE_M = 0.020


def chessboard_points(pattern: tuple[int, int] = PATTERN, square: float = SQUARE_M) -> np.ndarray:
    """Inner-corner coordinates on the board plane z = 0, row-major as OpenCV reports them."""
    cols, rows = pattern
    grid = np.mgrid[0:cols, 0:rows].T.reshape(-1, 2).astype(np.float64) * square
    return np.column_stack([grid, np.zeros(len(grid))])


def render_chessboard(K: np.ndarray, rvec: np.ndarray, tvec: np.ndarray, image_size: tuple[int, int],
                      pattern: tuple[int, int] = PATTERN, square: float = SQUARE_M,
                      dist: np.ndarray | None = None, px_per_square: int = 40, noise: float = 0.0,
                      seed: int = 0) -> np.ndarray:
    """A grey image of the board seen by camera ``K`` at pose ``(rvec, tvec)`` (board -> camera).

    The board (pattern + 1 squares each way plus one square of white margin) is drawn as a
    texture and warped by the plane homography; with ``dist`` the image is additionally
    distorted through a remap (per-pixel undistortPoints). ``noise`` is grey-level std.
    """
    cols, rows = pattern[0] + 1, pattern[1] + 1
    s = px_per_square
    tex = np.full(((rows + 2) * s, (cols + 2) * s), 255, np.uint8)
    for r in range(rows):
        for c in range(cols):
            if (r + c) % 2 == 0:
                tex[(r + 1) * s:(r + 2) * s, (c + 1) * s:(c + 2) * s] = 0
    # texture pixel (u, v) -> board point: the first inner corner is the edge between texture
    # pixels 2s-1 and 2s, i.e. at coordinate 2s - 1/2 (pixel centres are integers)
    off = -2 * square + 0.5 * square / s
    tex_to_board = np.array([[square / s, 0, off], [0, square / s, off], [0, 0, 1]])
    R, _ = cv2.Rodrigues(np.asarray(rvec, np.float64))
    board_to_img = K @ np.column_stack([R[:, 0], R[:, 1], np.asarray(tvec, np.float64).reshape(3)])
    H = board_to_img @ tex_to_board
    w, h = image_size
    if dist is None or not np.any(dist):
        img = cv2.warpPerspective(tex, H, (w, h), flags=cv2.INTER_AREA, borderValue=128)
    else:
        # distorted pixel -> undistorted pixel -> texture
        uv = np.stack(np.meshgrid(np.arange(w), np.arange(h)), -1).reshape(-1, 1, 2).astype(np.float64)
        und = cv2.undistortPoints(uv, K, dist, P=K).reshape(-1, 2)
        src = cv2.perspectiveTransform(und.reshape(-1, 1, 2), np.linalg.inv(H)).reshape(h, w, 2)
        img = cv2.remap(tex, src[..., 0].astype(np.float32), src[..., 1].astype(np.float32),
                        cv2.INTER_LINEAR, borderValue=128)
    if noise > 0:
        rng = np.random.default_rng(seed)
        img = np.clip(img + rng.normal(0, noise, img.shape), 0, 255).astype(np.uint8)
    return img


def detect_corners(image: np.ndarray, pattern: tuple[int, int] = PATTERN) -> np.ndarray | None:
    """Sub-pixel inner corners ``(N, 2)`` of the chessboard, or None where it is not found."""
    grey = image if image.ndim == 2 else cv2.cvtColor(image, cv2.COLOR_BGR2GRAY)
    found, corners = cv2.findChessboardCorners(grey, pattern, flags=cv2.CALIB_CB_ADAPTIVE_THRESH
                                               | cv2.CALIB_CB_NORMALIZE_IMAGE)
    if not found:
        return None
    crit = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 50, 1e-4)
    corners = cv2.cornerSubPix(grey, corners, (5, 5), (-1, -1), crit)
    return corners.reshape(-1, 2).astype(np.float64)


@dataclass(frozen=True)
class Intrinsics:
    K: np.ndarray
    dist: np.ndarray
    rms_px: float  # re-projection RMS over all views (OpenCV's calibrateCamera result)
    n_views: int
    image_size: tuple[int, int]


def calibrate_intrinsics(images, pattern: tuple[int, int] = PATTERN, square: float = SQUARE_M,
                         fix_skew: bool = True) -> Intrinsics:
    """Zhang's method on chessboard views (images where the board is not found are skipped).

    The thesis's K has a skew gamma; OpenCV's model fixes it to zero, which is exact for
    modern sensors (and in the Simitate calibration files, gamma = 0).
    """
    obj, img, size = [], [], None
    for image in images:
        size = (image.shape[1], image.shape[0])
        corners = detect_corners(image, pattern)
        if corners is not None:
            obj.append(chessboard_points(pattern, square).astype(np.float32))
            img.append(corners.astype(np.float32))
    if len(obj) < 3:
        raise ValueError(f"the chessboard was found in {len(obj)} views; Zhang's method needs at least 3")
    rms, K, dist, _, _ = cv2.calibrateCamera(obj, img, size, None, None)
    return Intrinsics(K, dist.reshape(-1), float(rms), len(obj), size)


@dataclass(frozen=True)
class Extrinsics:
    """``T_cam<-world`` (R, t) and its re-projection errors in pixels."""

    R: np.ndarray
    t: np.ndarray
    errors_px: np.ndarray

    @property
    def T_cam_world(self) -> np.ndarray:
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = self.R, self.t
        return T

    @property
    def T_world_cam(self) -> np.ndarray:
        """The optical centre in world (motion-capture) coordinates."""
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = self.R.T, -self.R.T @ self.t
        return T

    @property
    def rms_px(self) -> float:
        return float(np.sqrt(np.mean(self.errors_px**2)))


def reprojection_errors(world: np.ndarray, image: np.ndarray, R: np.ndarray, t: np.ndarray,
                        K: np.ndarray, dist: np.ndarray | None = None) -> np.ndarray:
    """Per-point distance in pixels between observed and projected points."""
    rvec, _ = cv2.Rodrigues(R)
    proj, _ = cv2.projectPoints(np.asarray(world, np.float64), rvec, np.asarray(t, np.float64), K,
                                None if dist is None else np.asarray(dist, np.float64))
    return np.linalg.norm(proj.reshape(-1, 2) - np.asarray(image).reshape(-1, 2), axis=1)


def calibrate_extrinsics(world_points: np.ndarray, image_points: np.ndarray, K: np.ndarray,
                         dist: np.ndarray | None = None, lm_iterations: int = 50) -> Extrinsics:
    """Camera pose from checkerboard-centre correspondences (world, mocap) <-> (image, px).

    An initial PnP (EPnP for general point sets) is refined by Levenberg-Marquardt on the
    re-projection error (``cv2.solvePnPRefineLM``), the minimisation of Sec. 7.3.3.
    """
    world = np.asarray(world_points, np.float64).reshape(-1, 3)
    image = np.asarray(image_points, np.float64).reshape(-1, 2)
    if len(world) < 6 or len(world) != len(image):
        raise ValueError(f"need >= 6 matching correspondences, got {len(world)} / {len(image)}")
    d = None if dist is None else np.asarray(dist, np.float64)
    ok, rvec, tvec = cv2.solvePnP(world, image, K, d, flags=cv2.SOLVEPNP_EPNP)
    if not ok:
        raise ValueError("PnP failed")
    crit = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_COUNT, lm_iterations, 1e-12)
    rvec, tvec = cv2.solvePnPRefineLM(world, image, K, d, rvec, tvec, crit)
    R, _ = cv2.Rodrigues(rvec)
    t = tvec.reshape(3)
    return Extrinsics(R, t, reprojection_errors(world, image, R, t, K, d))


def rigid_body_to_optical(T_world_body: np.ndarray, T_world_optical: np.ndarray) -> np.ndarray:
    """``T_body<-optical``: the fixed offset between the camera's motion-capture rigid body and
    its optical centre (the ``kinect2_mocap -> kinect2_link`` transform of the recordings)."""
    return np.linalg.inv(T_world_body) @ T_world_optical
