"""Related skeleton image representations compared in Table 5.10 (thesis §5.2, §5.5.4).

Re-implemented from their papers' descriptions (the thesis used the public SkeleMotion code and
re-implementations of TSSI and Skepxels); all return ``H x W x 3`` uint8 RGB with time along the
width:

* :func:`tssi`: Tree Structure Skeleton Image. Yang, Li, Wu, Lu, Cai, Zhou, "Action Recognition
  with Spatio-Temporal Visual Attention on Skeleton Image Sequences", IEEE TCSVT 29(8), 2019. Rows
  follow a depth-first traversal of the skeleton tree from the lower chest that revisits a joint
  on the way back (49 rows for the 25 Kinect v2 joints; :attr:`JointLayout.tssi_order`),
  columns are frames, channels x, y, z, scaled over the whole image.
* :func:`skepxels`: Liu, Akhtar, Mian, "Skepxels: Spatio-temporal Image Representation of Human
  Skeleton Joints for Action Recognition", CVPR Workshops 2019. A skepxel is a ``g x g`` patch
  (``g = ceil(sqrt(V))``, 5 x 5 for 25 joints) holding every joint's (x, y, z) once in a fixed
  permutation; each frame gives ``K`` skepxels with sufficiently different permutations, stacked
  vertically; frames are laid out along the width with the permutation fixed per row of skepxels.
* :func:`skelemotion_magnitude`, :func:`skelemotion_orientation`, :func:`skelemotion_fusion`:
  Caetano, Sena, Brémond, dos Santos, Schwartz, "SkeleMotion: A New Representation of Skeleton
  Joint Sequences Based on Motion Information for 3D Action Recognition", AVSS 2019. Motion
  vectors ``D = P(t + d) - P(t)`` per joint, joints in TSSI order vertically; the magnitude image
  is the Euclidean norm of D (grey), the orientation image holds "the angles between the motion
  vector and the coordinate axes" (thesis §5.2), ``arccos(D_a / |D|)`` for a = x, y, z, in its
  three channels (0 where a joint does not move). Several temporal distances ``d`` (Temporal Scale
  Aggregation) are stacked vertically. The fusion ("MagnitudeOrientation", Table 5.10) is an early
  fusion on the representation level; the thesis does not say how, and we stack the magnitude
  image above the orientation image.

Skepxels and SkeleMotion need only 3-D points, so they also accept MoCap markers or any signals
grouped in triples (then in file order); TSSI needs the skeleton tree and raises otherwise.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Sequence

import numpy as np

from thesis_lib.data.sample import SKELETON_AXES, Sample

from ._common import check_size, joint_order, minmax, point_sequence, resample, to_uint8


def _auto_order(sample: Sample, order: str) -> str:
    if order == "auto":
        return "tssi" if sample.axes == SKELETON_AXES and sample.layout else "file"
    return order


def tssi(sample: Sample, *, width: int | None = None) -> np.ndarray:
    """The TSSI image: ``(persons x len(tssi_order)) x W x 3``."""
    width = check_size("width", width)
    pts = point_sequence(sample)[:, joint_order(sample, "tssi")]
    if width is not None:
        pts = resample(pts, width, axis=0)
    return to_uint8(minmax(pts.transpose(1, 0, 2))[0])


@lru_cache(maxsize=32)
def skepxel_permutations(n_joints: int, n_skepxels: int, seed: int = 0, candidates: int = 64) -> np.ndarray:
    """``K x g*g`` joint permutations (``-1`` marks an empty cell), chosen greedily to differ.

    The first skepxel is in joint order; each further one is the candidate (of ``candidates``
    seeded random permutations) that creates the most grid-neighbour joint pairs not yet adjacent
    in an earlier skepxel, so that the stacked skepxels expose different joint neighbourhoods to
    the convolutions (Liu et al.'s "sufficiently different" permutations).
    """
    g = int(np.ceil(np.sqrt(n_joints)))
    cells = g * g
    rng = np.random.default_rng(seed)
    grid = np.arange(cells).reshape(g, g)
    pairs = np.concatenate([np.stack([grid[:, :-1].ravel(), grid[:, 1:].ravel()], 1),
                            np.stack([grid[:-1].ravel(), grid[1:].ravel()], 1)])
    base = np.concatenate([np.arange(n_joints), -np.ones(cells - n_joints, dtype=np.int64)])
    chosen = [base]
    seen = np.zeros((n_joints, n_joints), dtype=bool)

    def mark(perm):
        a, b = perm[pairs[:, 0]], perm[pairs[:, 1]]
        ok = (a >= 0) & (b >= 0)
        seen[a[ok], b[ok]] = seen[b[ok], a[ok]] = True

    def score(perm):
        a, b = perm[pairs[:, 0]], perm[pairs[:, 1]]
        ok = (a >= 0) & (b >= 0)
        return int((~seen[a[ok], b[ok]]).sum())

    mark(base)
    for _ in range(1, n_skepxels):
        cands = [rng.permutation(base) for _ in range(candidates)]
        best = max(cands, key=score)
        chosen.append(best)
        mark(best)
    return np.stack(chosen)


def skepxels(sample: Sample, *, n_skepxels: int = 5, seed: int = 0, width: int | None = None) -> np.ndarray:
    """The Skepxel image: ``(persons x K x g) x (frames x g) x 3``.

    ``width`` resamples the frames first (so the image is ``width x g`` wide).
    """
    k = check_size("n_skepxels", n_skepxels, False)
    width = check_size("width", width)
    if sample.axes == SKELETON_AXES:
        x = np.asarray(sample.data, dtype=np.float64)
        persons = [np.nan_to_num(x[m]) for m in range(x.shape[0])]  # each T x V x 3
    else:
        persons = [point_sequence(sample)]
    if width is not None:
        persons = [resample(p, width, axis=0) for p in persons]
    t, v, _ = persons[0].shape
    perms = skepxel_permutations(v, k, seed)
    g = int(np.ceil(np.sqrt(v)))
    blocks = []
    for p in persons:
        padded = np.concatenate([p, np.zeros((t, 1, 3))], axis=1)  # index -1 -> the zero joint
        cellvals = padded[:, perms]  # T x K x g*g x 3
        # (T, K, g, g, 3) -> rows (K, g_row), columns (T, g_col)
        blocks.append(cellvals.reshape(t, k, g, g, 3).transpose(1, 2, 0, 3, 4).reshape(k * g, t * g, 3))
    return to_uint8(minmax(np.concatenate(blocks, axis=0))[0])


def motion_vectors(sample: Sample, distance: int = 1, order: str = "auto") -> np.ndarray:
    """``(T - d) x P x 3`` motion vectors ``P(t + d) - P(t)`` in the chosen row order."""
    pts = point_sequence(sample)[:, joint_order(sample, _auto_order(sample, order))]
    d = int(distance)
    if not 1 <= d < pts.shape[0]:
        raise ValueError(f"temporal distance {d} needs more than {d} frames, got {pts.shape[0]}")
    return pts[d:] - pts[:-d]


def _per_distance(sample: Sample, distances: Sequence[int], order: str, width: int | None, fn) -> np.ndarray:
    distances = (distances,) if np.isscalar(distances) else tuple(distances)
    mv = [motion_vectors(sample, d, order) for d in distances]
    w = check_size("width", width) or min(m.shape[0] for m in mv)
    return np.concatenate([fn(resample(m, w, axis=0)).transpose(1, 0, 2) for m in mv], axis=0)


def _magnitude(mv: np.ndarray) -> np.ndarray:
    mag = np.linalg.norm(mv, axis=-1, keepdims=True)
    return np.repeat(minmax(mag)[0], 3, axis=-1)


def _orientation(mv: np.ndarray) -> np.ndarray:
    norm = np.linalg.norm(mv, axis=-1, keepdims=True)
    cos = np.divide(mv, norm, out=np.zeros_like(mv), where=norm > 0)
    ang = np.where(norm > 0, np.arccos(np.clip(cos, -1.0, 1.0)), 0.0)
    return ang / np.pi  # [0, pi] -> [0, 1]


def skelemotion_magnitude(sample: Sample, *, distances: Sequence[int] = (1,), order: str = "auto",
                          width: int | None = None) -> np.ndarray:
    """SkeleMotion magnitude image, ``(len(distances) x P) x W x 3`` (grey in all channels)."""
    return to_uint8(_per_distance(sample, distances, order, width, _magnitude))


def skelemotion_orientation(sample: Sample, *, distances: Sequence[int] = (1,), order: str = "auto",
                            width: int | None = None) -> np.ndarray:
    """SkeleMotion orientation image: the angles to the x, y, z axes in R, G, B."""
    return to_uint8(_per_distance(sample, distances, order, width, _orientation))


def skelemotion_fusion(sample: Sample, *, distances: Sequence[int] = (1,), order: str = "auto",
                       width: int | None = None) -> np.ndarray:
    """SkeleMotion MagnitudeOrientation: the magnitude image stacked above the orientation image."""
    return np.concatenate([skelemotion_magnitude(sample, distances=distances, order=order, width=width),
                           skelemotion_orientation(sample, distances=distances, order=order, width=width)], axis=0)
