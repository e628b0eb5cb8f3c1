"""Trajectory and effect metrics of the Simitate benchmark (thesis Ch. 7, Sec. 7.4).

Poses are homogeneous SE(3) matrices, stacked as ``(N, 4, 4)`` arrays. Everything here is
written from the definitions of the thesis and of the papers it cites:

* the inverse motion-compensation operator (Kuemmerle et al. 2009), ``a ⊖ b = b^-1 a``, the
  motion that takes pose ``b`` to pose ``a`` expressed in ``b``'s frame (:func:`ominus`);
* the absolute pose error ``APE := p_e ⊖ p_g`` (Sec. 7.4.1, :func:`ape`);
* the relative pose error between consecutive (or ``delta``-spaced) poses, as in Sturm et al.
  2012, ``E_i = (Q_i ⊖ Q_j)^-1 ... = (Q_j ⊖ Q_i) ⊖ (P_j ⊖ P_i)`` (:func:`rpe`), and the trajectory
  error ``RMSE(RPE_1:m) = sqrt(1/m sum ||RPE_j||^2)`` of Sec. 7.4.2 (:func:`trajectory_error`),
  which is invariant to where (and, for full poses, in which orientation) the imitation happens;
* the effect metric of Sec. 7.4.1: APE of the final object pose and the RPE against the ``n``
  surrounding objects, skipping the rotation about z for rotation-symmetric objects
  (:func:`effect_ape`, :func:`effect_rpe`);
* time association with a maximum stamp difference (:func:`associate`) and Umeyama / Horn
  least-squares alignment with and without scale, or none (:func:`align`).

Statistics follow the usual SLAM-benchmark convention (min, max, mean, median, RMSE, population
std, SSE). ``tests/metrics/test_trajectory.py`` checks them against evo to 1e-9.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from scipy.spatial.transform import Rotation

Relation = Literal["translation", "rotation_angle", "rotation_part", "full"]
Alignment = Literal["none", "se3", "sim3"]
RELATIONS = ("translation", "rotation_angle", "rotation_part", "full")
ALIGNMENTS = ("none", "se3", "sim3")


# -- SE(3) ------------------------------------------------------------------------------------
def se3(rotation: np.ndarray | None = None, translation: np.ndarray | None = None) -> np.ndarray:
    """Homogeneous matrices from ``(..., 3, 3)`` rotations and ``(..., 3)`` translations."""
    if rotation is None and translation is None:
        return np.eye(4)
    shape = (np.shape(rotation)[:-2] if rotation is not None else np.shape(translation)[:-1])
    out = np.broadcast_to(np.eye(4), (*shape, 4, 4)).copy()
    if rotation is not None:
        out[..., :3, :3] = rotation
    if translation is not None:
        out[..., :3, 3] = translation
    return out


def se3_from_pq(translation: np.ndarray, quat_xyzw: np.ndarray | None = None) -> np.ndarray:
    """Poses from translations ``(N, 3)`` and quaternions ``(N, 4)`` in ROS order x, y, z, w.

    Quaternions are normalised (motion-capture quaternions carry rounding); ``None`` means
    identity orientation, used for position-only trajectories (hand keypoints, end effector).
    """
    translation = np.asarray(translation, dtype=np.float64)
    if quat_xyzw is None:
        return se3(None, translation) if translation.ndim > 1 else se3(np.eye(3), translation)
    rot = Rotation.from_quat(np.asarray(quat_xyzw, dtype=np.float64)).as_matrix()
    return se3(rot, translation)


def se3_inverse(poses: np.ndarray) -> np.ndarray:
    """Closed-form inverse ``[R^T | -R^T t]`` of ``(..., 4, 4)`` rigid transforms."""
    rt = np.swapaxes(poses[..., :3, :3], -1, -2)
    return se3(rt, -np.einsum("...ij,...j->...i", rt, poses[..., :3, 3]))


def ominus(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The inverse motion-compensation operator ``a ⊖ b = b^-1 a`` (Kuemmerle et al. 2009).

    The relative transformation that moves pose ``b`` onto pose ``a``, expressed in ``b``.
    Broadcasts over leading dimensions.
    """
    return se3_inverse(b) @ a


def rotation_angle(rotations: np.ndarray) -> np.ndarray:
    """Angle in radians (norm of the rotation vector) of ``(..., 3, 3)`` rotation matrices."""
    r = np.asarray(rotations)
    flat = r.reshape(-1, 3, 3)
    return Rotation.from_matrix(flat).magnitude().reshape(r.shape[:-2])


def tilt_angle(rotations: np.ndarray) -> np.ndarray:
    """Angle between the rotated and the original z axis: the rotation with the part about z
    removed, used for rotation-symmetric objects (Sec. 7.4.1, Fig. 7.10)."""
    z = np.asarray(rotations)[..., 2, 2]  # e_z . R e_z
    return np.arccos(np.clip(z, -1.0, 1.0))


# -- trajectories ----------------------------------------------------------------------------
@dataclass(frozen=True)
class Trajectory:
    """A timestamped pose trajectory: ``stamps`` (N,) in seconds, ``poses`` (N, 4, 4)."""

    stamps: np.ndarray
    poses: np.ndarray
    name: str = ""
    meta: dict = field(default_factory=dict, compare=False)

    def __post_init__(self):
        stamps = np.asarray(self.stamps, dtype=np.float64).reshape(-1)
        poses = np.asarray(self.poses, dtype=np.float64)
        if poses.ndim != 3 or poses.shape[1:] != (4, 4):
            raise ValueError(f"poses must be (N, 4, 4), got {poses.shape}")
        if len(stamps) != len(poses):
            raise ValueError(f"{len(stamps)} stamps for {len(poses)} poses")
        object.__setattr__(self, "stamps", stamps)
        object.__setattr__(self, "poses", poses)

    @classmethod
    def from_positions(cls, stamps, positions, quat_xyzw=None, name: str = "") -> "Trajectory":
        return cls(np.asarray(stamps, dtype=np.float64), se3_from_pq(positions, quat_xyzw), name)

    def __len__(self) -> int:
        return len(self.stamps)

    @property
    def positions(self) -> np.ndarray:
        return self.poses[:, :3, 3]

    @property
    def rotations(self) -> np.ndarray:
        return self.poses[:, :3, :3]

    @property
    def duration(self) -> float:
        return float(self.stamps[-1] - self.stamps[0]) if len(self) else 0.0

    @property
    def path_length(self) -> float:
        """Length of the polyline through the positions, in metres."""
        return float(np.linalg.norm(np.diff(self.positions, axis=0), axis=1).sum())

    def subset(self, index) -> "Trajectory":
        return Trajectory(self.stamps[index], self.poses[index], self.name, self.meta)

    def transformed(self, transform: np.ndarray, scale: float = 1.0) -> "Trajectory":
        """``T · (s ⊙ P)``: positions scaled by ``scale``, then every pose left-multiplied by T."""
        poses = self.poses.copy()
        poses[:, :3, 3] *= scale
        return Trajectory(self.stamps, transform @ poses, self.name, self.meta)

    def shifted(self, dt: float) -> "Trajectory":
        return Trajectory(self.stamps + dt, self.poses, self.name, self.meta)


# -- association and alignment ---------------------------------------------------------------
def nearest_stamps(stamps: np.ndarray, queries: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Index of the nearest entry of sorted ``stamps`` for each query (ties go to the earlier)
    and the absolute time difference."""
    stamps = np.asarray(stamps, dtype=np.float64)
    queries = np.asarray(queries, dtype=np.float64)
    right = np.clip(np.searchsorted(stamps, queries, side="right"), 0, len(stamps) - 1)
    left = np.clip(right - 1, 0, len(stamps) - 1)
    d_right = np.abs(stamps[right] - queries)
    d_left = np.abs(queries - stamps[left])
    take_left = d_left <= d_right
    index = np.where(take_left, left, right)
    return index, np.where(take_left, d_left, d_right)


def associate(stamps_a: np.ndarray, stamps_b: np.ndarray, max_dt: float = 0.01,
              offset_b: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Pairs of indices ``(ia, ib)`` matching two stamp sequences in time.

    Every stamp of the sequence with fewer entries (so that none of its poses is lost; ``b``
    on a tie, the usual convention of ground truth first, estimate second) is paired with the nearest stamp of the other (after adding ``offset_b`` to ``stamps_b``);
    pairs further apart than ``max_dt`` seconds are dropped. The denser sequence may be
    used more than once. Both index arrays come back in the order of the sparser sequence.
    """
    a = np.asarray(stamps_a, dtype=np.float64)
    b = np.asarray(stamps_b, dtype=np.float64) + offset_b
    b_sparser = len(b) <= len(a)
    short, long_ = (b, a) if b_sparser else (a, b)
    order = np.argsort(long_, kind="stable")
    near, dt = nearest_stamps(long_[order], short)
    keep = np.flatnonzero(dt <= max_dt)
    i_short, i_long = keep, order[near[keep]]
    if len(keep) == 0:
        raise ValueError(f"no stamps match within max_dt={max_dt} s (offset {offset_b} s)")
    return (i_long, i_short) if b_sparser else (i_short, i_long)


def associate_trajectories(gt: Trajectory, est: Trajectory, max_dt: float = 0.01,
                           offset: float = 0.0) -> tuple[Trajectory, Trajectory]:
    """The two trajectories reduced to their time-associated pairs (see :func:`associate`)."""
    ig, ie = associate(gt.stamps, est.stamps, max_dt, offset)
    return gt.subset(ig), est.subset(ie)


@dataclass(frozen=True)
class Sim3:
    """``x -> scale * R x + t``, the result of :func:`umeyama`."""

    rotation: np.ndarray
    translation: np.ndarray
    scale: float = 1.0

    @property
    def matrix(self) -> np.ndarray:
        return se3(self.rotation, self.translation)

    def apply(self, points: np.ndarray) -> np.ndarray:
        return self.scale * np.asarray(points) @ self.rotation.T + self.translation


def umeyama(source: np.ndarray, target: np.ndarray, with_scale: bool = False) -> Sim3:
    """Least-squares similarity (or rigid) transform mapping ``source`` (N, 3) onto ``target``.

    Umeyama (1991), eqs. 34-43 (the SVD form of Horn's closed-form absolute orientation):
    centre both point sets, SVD of the cross-covariance, a reflection guard, then scale
    ``trace(D S) / sigma_source^2`` and translation from the centroids.
    """
    x = np.asarray(source, dtype=np.float64)
    y = np.asarray(target, dtype=np.float64)
    if x.shape != y.shape or x.ndim != 2:
        raise ValueError(f"point sets must have equal (N, d) shapes, got {x.shape} and {y.shape}")
    n, d = x.shape
    mx, my = x.mean(axis=0), y.mean(axis=0)
    xc, yc = x - mx, y - my
    sigma_x = (xc**2).sum() / n
    u, sv, vt = np.linalg.svd(yc.T @ xc / n)
    if np.count_nonzero(sv > np.finfo(float).eps) < d - 1:
        raise ValueError("degenerate point configuration: alignment is not defined")
    s = np.ones(d)
    if np.linalg.det(u) * np.linalg.det(vt) < 0:
        s[-1] = -1.0  # the closest proper rotation, not a reflection
    rotation = (u * s) @ vt
    scale = float((sv * s).sum() / sigma_x) if with_scale else 1.0
    return Sim3(rotation, my - scale * rotation @ mx, scale)


def align(est: Trajectory, gt: Trajectory, method: Alignment = "se3") -> tuple[Trajectory, Sim3]:
    """Align the (associated) estimate to the ground truth on positions.

    ``"none"`` leaves it as is, ``"se3"`` finds the best rotation and translation, ``"sim3"``
    adds a scale. Returns the aligned estimate and the transformation applied.
    """
    if method not in ALIGNMENTS:
        raise ValueError(f"alignment must be one of {ALIGNMENTS}, not {method!r}")
    if len(est) != len(gt):
        raise ValueError("align needs associated trajectories of equal length")
    if method == "none":
        return est, Sim3(np.eye(3), np.zeros(3), 1.0)
    sim = umeyama(est.positions, gt.positions, with_scale=(method == "sim3"))
    return est.transformed(sim.matrix, sim.scale), sim


# -- pose errors ------------------------------------------------------------------------------
def _relation_error(error_poses: np.ndarray, relation: Relation) -> np.ndarray:
    if relation == "translation":
        return np.linalg.norm(error_poses[:, :3, 3], axis=1)
    if relation == "rotation_angle":
        return rotation_angle(error_poses[:, :3, :3])
    if relation == "rotation_part":
        return np.linalg.norm(error_poses[:, :3, :3] - np.eye(3), axis=(1, 2))
    if relation == "full":
        return np.linalg.norm(error_poses - np.eye(4), axis=(1, 2))
    raise ValueError(f"relation must be one of {RELATIONS}, not {relation!r}")


def ape(gt: Trajectory, est: Trajectory, relation: Relation = "translation") -> np.ndarray:
    """Per-pose absolute pose error ``p_e ⊖ p_g`` (Sec. 7.4.1) of associated trajectories.

    ``translation``: metres; ``rotation_angle``: radians; ``rotation_part``: ``||R - I||_F``;
    ``full``: ``||E - I||_F``.
    """
    if len(gt) != len(est):
        raise ValueError("APE needs associated trajectories of equal length")
    return _relation_error(ominus(est.poses, gt.poses), relation)


def pair_indices(n: int, delta: int = 1, all_pairs: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Index pairs ``(i, i + delta)``: consecutive steps of ``delta`` or, with ``all_pairs``,
    every start ``i``."""
    if delta < 1:
        raise ValueError("delta must be a positive number of frames")
    start = np.arange(0, n - delta) if all_pairs else np.arange(0, n - delta, delta)
    if len(start) == 0:
        raise ValueError(f"delta={delta} leaves no pairs among {n} poses")
    return start, start + delta


def rpe(gt: Trajectory, est: Trajectory, relation: Relation = "translation", delta: int = 1,
        all_pairs: bool = False) -> np.ndarray:
    """Per-pair relative pose error ``(P_j ⊖ P_i) ⊖ (Q_j ⊖ Q_i)``, ``j = i + delta`` frames
    (Sturm et al. 2012): how much the estimate's motion differs from the ground-truth motion,
    independent of where either trajectory lies."""
    if len(gt) != len(est):
        raise ValueError("RPE needs associated trajectories of equal length")
    i, j = pair_indices(len(gt), delta, all_pairs)
    motion_gt = ominus(gt.poses[j], gt.poses[i])
    motion_est = ominus(est.poses[j], est.poses[i])
    return _relation_error(ominus(motion_est, motion_gt), relation)


def trajectory_error(gt: Trajectory, est: Trajectory, delta: int = 1) -> float:
    """``RMSE(RPE_1:m) = sqrt(1/m sum_j ||RPE_j||^2)``, the trajectory metric of Sec. 7.4.2."""
    return statistics(rpe(gt, est, "translation", delta))["rmse"]


# -- statistics -------------------------------------------------------------------------------
STATISTICS = ("min", "max", "mean", "median", "rmse", "std", "sse", "n")


def statistics(errors: np.ndarray) -> dict[str, float]:
    """min, max, mean, median, RMSE, population std, SSE and count of an error vector."""
    e = np.asarray(errors, dtype=np.float64).reshape(-1)
    if e.size == 0:
        raise ValueError("no errors to summarise")
    sq = e * e
    return {"min": float(e.min()), "max": float(e.max()), "mean": float(e.mean()),
            "median": float(np.median(e)), "rmse": float(np.sqrt(sq.mean())),
            "std": float(e.std()), "sse": float(sq.sum()), "n": int(e.size)}


# -- effect metric (Sec. 7.4.1) ---------------------------------------------------------------
def _pose_errors(error_poses: np.ndarray, symmetric: bool) -> tuple[np.ndarray, np.ndarray]:
    t = np.linalg.norm(error_poses[..., :3, 3], axis=-1)
    rot = error_poses[..., :3, :3]
    r = tilt_angle(rot) if symmetric else rotation_angle(rot)
    return t, r


@dataclass(frozen=True)
class EffectError:
    """Translation (m) and rotation (rad) error of an object's final pose, per reference."""

    translation: np.ndarray
    rotation: np.ndarray
    symmetric: bool

    @property
    def sum_squared(self) -> tuple[float, float]:
        """The thesis's ``sum_j (p_e ⊖ p_g,j)^2``, for translation and rotation."""
        return float((self.translation**2).sum()), float((self.rotation**2).sum())

    @property
    def mean(self) -> tuple[float, float]:
        return float(self.translation.mean()), float(self.rotation.mean())


def effect_ape(final_pose: np.ndarray, goal_pose: np.ndarray, symmetric: bool = False) -> EffectError:
    """``APE := p_e ⊖ p_g`` of the final object pose against the demonstrated end pose.

    For rotation-symmetric objects (bowls, mugs seen as cylinders) the rotation about the
    object's z axis is skipped: only the tilt of z is counted.
    """
    t, r = _pose_errors(ominus(np.asarray(final_pose), np.asarray(goal_pose))[None], symmetric)
    return EffectError(t, r, symmetric)


def effect_rpe(final_pose: np.ndarray, final_surrounding: np.ndarray, goal_pose: np.ndarray,
               goal_surrounding: np.ndarray, symmetric: bool = False) -> EffectError:
    """RPE of the final object pose against the ``n`` surrounding objects (Sec. 7.4.1).

    For each surrounding object ``j`` the imitated relative pose ``p_e ⊖ s_e,j`` is compared
    with the demonstrated one ``p_g ⊖ s_g,j``: the error ``(p_e ⊖ s_e,j) ⊖ (p_g ⊖ s_g,j)``.
    ``final_surrounding`` / ``goal_surrounding`` are ``(n, 4, 4)``; where the surrounding
    objects did not move both are the same poses. ``EffectError.sum_squared`` is the thesis's
    ``sum_j (...)^2``; ``EffectError.mean`` the per-object average it reports.
    """
    rel_e = ominus(np.asarray(final_pose)[None], np.asarray(final_surrounding))
    rel_g = ominus(np.asarray(goal_pose)[None], np.asarray(goal_surrounding))
    t, r = _pose_errors(ominus(rel_e, rel_g), symmetric)
    return EffectError(t, r, symmetric)


# -- one call for tables and the command line ------------------------------------------------
def evaluate(gt: Trajectory, est: Trajectory, *, alignment: Alignment = "none", max_dt: float = 0.01,
             offset: float = 0.0, metrics: tuple[str, ...] = ("ape", "rpe"),
             relations: tuple[Relation, ...] = ("translation",), delta: int = 1) -> dict:
    """Associate, align, and summarise APE / RPE: the protocol every Ch. 7 table states.

    Returns ``{"settings": ..., "ape": {relation: stats}, "rpe": {...}, "alignment": {...}}``.
    """
    gt_a, est_a = associate_trajectories(gt, est, max_dt, offset)
    est_al, sim = align(est_a, gt_a, alignment)
    out = {"settings": {"alignment": alignment, "max_dt": max_dt, "offset": offset, "delta": delta,
                        "n_gt": len(gt), "n_est": len(est), "n_associated": len(gt_a)},
           "alignment": {"rotation": sim.rotation.tolist(), "translation": sim.translation.tolist(),
                         "scale": sim.scale}}
    for metric in metrics:
        fn = {"ape": ape, "rpe": lambda g, e, r: rpe(g, e, r, delta)}[metric]
        out[metric] = {rel: statistics(fn(gt_a, est_al, rel)) for rel in relations}
    return out
