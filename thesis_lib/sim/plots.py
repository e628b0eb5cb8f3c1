"""Trajectory figures of Ch. 7 (analogues of Figs. 7.9, 7.11, 7.12): ground truth, estimate and
the robot's end effector, the end effector coloured by its translation error."""

from __future__ import annotations

import numpy as np


def plot_imitation(ax, gt_xyz: np.ndarray, est_xyz: np.ndarray | None, ee_xyz: np.ndarray,
                   error: np.ndarray, title: str = "", vmax: float | None = None):
    """Draw on a 3-D axis; returns the scatter (for a colour bar). Positions in metres, world frame."""
    ax.plot(*gt_xyz.T, color="k", lw=1.2, label="ground truth hand")
    if est_xyz is not None:
        ax.plot(*est_xyz.T, color="tab:blue", lw=0.6, alpha=0.5, label="keypoint estimate")
    sc = ax.scatter(*ee_xyz.T, c=error, cmap="viridis", s=4, vmin=0, vmax=vmax, label="end effector")
    ax.set_xlabel("x [m]"); ax.set_ylabel("y [m]"); ax.set_zlabel("z [m]")
    ax.set_title(title, fontsize=9)
    return sc


def plot_metric_illustration(ax_a, ax_b, seed: int = 0):
    """Fig. 7.11: a displaced but undistorted copy (RMSE of RPE = 0) and a distorted one (> 0)."""
    from ..metrics.trajectory import Trajectory, trajectory_error

    t = np.linspace(0, 2 * np.pi, 100)
    gt = np.column_stack([np.cos(t) * 0.2, np.sin(t) * 0.2, np.zeros_like(t)])
    rng = np.random.default_rng(seed)
    shifted = gt + [0.3, 0.1, 0.0]
    bent = gt * [1.0, 0.6, 1.0] + rng.normal(0, 0.005, gt.shape)
    for ax, est, label in ((ax_a, shifted, "(a)"), (ax_b, bent, "(b)")):
        e = trajectory_error(Trajectory.from_positions(t, gt), Trajectory.from_positions(t, est))
        ax.plot(gt[:, 0], gt[:, 1], color="tab:blue", label="ground truth")
        ax.plot(est[:, 0], est[:, 1], color="tab:red", label="imitated")
        ax.set_aspect("equal"); ax.set_title(f"{label} RMSE(RPE) = {e:.3f} m", fontsize=9)
    ax_a.legend(fontsize=7)
