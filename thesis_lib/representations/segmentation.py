"""Skeleton image representations for action segmentation with DETR (thesis §6.3.2).

A representation is assembled from three building blocks, named as in Tables 6.1-6.5:

Normalisation (per skeleton):
  ``raw``; ``nP`` (normPos: every frame shifted so that its hip centre is the origin); ``nPM``
  (shifted by the *mean* hip-centre position, keeping the movement); ``nRM`` (origin at the mean
  hip centre, x axis from joint 17 to joint 13 (right to left hip, 1-based Kinect v2 ids) of the
  mean skeleton, z axis the camera's up vector (+y in Kinect camera coordinates), ``y = z x x``;
  we remove x's vertical component before normalising so that the frame is orthonormal).

Features (stacked vertically in the order given, e.g. ``"pva"``):
  ``p`` joint positions; ``v`` their velocities (forward differences, the first frame 0);
  ``a`` the angles between adjacent edges along the depth-first (TSSI) traversal of the skeleton
  tree; ``A`` their rates of change. The traversal of Yang et al. is a closed walk (it starts and
  ends at the root); at each of its entries whose joint has two or more edges, the angle between
  the edges to the previous and the next entry (cyclically) is measured, in [0, pi]. Leaf entries
  only turn back along their single edge and are skipped. For the 25 Kinect v2 joints this gives
  49 - 7 = 42 angles, the thesis's number (the root appears at both ends of the walk, so its angle
  appears twice).

Coordinate encoding:
  ``RGB`` one row per joint, (x, y, z) in the colour channels; ``grayC`` rows
  ``[x_1..x_n, y_1..y_n, z_1..z_n]`` and ``grayJ`` rows ``[x_1, y_1, z_1, ..., z_n]`` of a grey
  image; one-dimensional features (angles) are one grey row each; ``k`` copies of each skeleton's
  image are stacked ("k x RGB"). ``sparse`` draws the selected features as signals with the sparse
  representation of §3.3.3 (:mod:`.sparse`) at ``sparse_height`` (420 px in Table 6.5).
  Each feature is scaled to [0, 255] separately (over the whole sequence), "as the range of values
  for angles differ from that of positions or velocities". We use min-max scaling per feature;
  Fig. 6.3's remark that the hip rows are black under nP (value 0) holds only where 0 is the
  feature's minimum, so the thesis's code may have scaled differently (not documented).

Joint order ``file`` (Kinect v2 ids) or ``tssi``. Second skeleton: ``none`` (the first only, the
thesis's default), ``both`` (the second skeleton's image stacked below; black where there is no
second skeleton) or ``hybrid`` (a copy of the first skeleton's image where there is none).

One column per frame (time left to right), unless ``width`` resamples time. Heights for the
Kinect v2 layout (:func:`height`): p/v with TSSI 3 x RGB 147 px, a/A 126, pv 294, pva 420,
pvaA 546; TSSI 6 x RGB p 294; TSSI 4 x RGB pa 364; 2 x pa both 364 (Tables 6.3-6.5).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from thesis_lib.data.layouts import JointLayout, get_layout
from thesis_lib.data.sample import Sample

from ._common import check_size, resample, skeleton_array, to_uint8
from .sparse import rasterize, signal_colors

NORMALIZATIONS = ("raw", "nP", "nPM", "nRM")
ENCODINGS = ("RGB", "grayC", "grayJ", "sparse")
ORDERS = ("file", "tssi")
SECOND = ("none", "both", "hybrid")
FEATURES = "pvaA"
UP = np.array([0.0, 1.0, 0.0])  # the camera's up vector in Kinect camera coordinates
_HIP_CENTRE = ("spine_base", "hip_center")


def _hip_indices(layout: JointLayout) -> tuple[int, int, int]:
    centre = next(layout.index(n) for n in _HIP_CENTRE if n in layout.joints)
    return centre, layout.index("hip_left"), layout.index("hip_right")


def normalize(skel: np.ndarray, layout: JointLayout, method: str) -> np.ndarray:
    """Normalise one ``T x V x 3`` skeleton sequence (see the module docstring)."""
    if method not in NORMALIZATIONS:
        raise ValueError(f"normalization must be one of {NORMALIZATIONS}, not {method!r}")
    if method == "raw" or not np.any(skel):
        return skel
    centre, left, right = _hip_indices(layout)
    if method == "nP":
        return skel - skel[:, centre:centre + 1]
    origin = skel[:, centre].mean(axis=0)
    if method == "nPM":
        return skel - origin
    mean = skel.mean(axis=0)
    ex = mean[left] - mean[right]  # joint 17 -> joint 13
    ex = ex - (ex @ UP) * UP
    norm = np.linalg.norm(ex)
    ex = ex / norm if norm > 0 else np.array([1.0, 0.0, 0.0])
    ez = UP
    ey = np.cross(ez, ex)
    rot = np.stack([ex, ey, ez])  # rows: the new axes in camera coordinates
    return (skel - origin) @ rot.T


@lru_cache(maxsize=8)
def angle_triples(layout_name: str) -> np.ndarray:
    """``n_angles x 3`` (previous, joint, next) joint indices of the angles along the TSSI walk."""
    layout = get_layout(layout_name)
    walk = list(layout.tssi_order)
    closed = walk[:-1]  # the walk returns to its start: treat it as a cycle
    n = len(closed)
    triples = []
    for i, j in enumerate(walk):
        if len(layout.neighbours[j]) < 2:
            continue  # a leaf: the walk only turns back along its single edge
        k = i % n
        triples.append((closed[(k - 1) % n], j, closed[(k + 1) % n]))
    return np.asarray(triples, dtype=np.intp)


def angles(skel: np.ndarray, layout: JointLayout) -> np.ndarray:
    """``T x n_angles`` angles in [0, pi] between adjacent edges along the TSSI walk."""
    tri = angle_triples(layout.name)
    u = skel[:, tri[:, 0]] - skel[:, tri[:, 1]]
    w = skel[:, tri[:, 2]] - skel[:, tri[:, 1]]
    denom = np.linalg.norm(u, axis=-1) * np.linalg.norm(w, axis=-1)
    cos = np.divide((u * w).sum(-1), denom, out=np.zeros(denom.shape), where=denom > 0)
    return np.where(denom > 0, np.arccos(np.clip(cos, -1.0, 1.0)), 0.0)


def _rate(x: np.ndarray) -> np.ndarray:
    return np.diff(x, axis=0, prepend=x[:1])


def _scaled(x: np.ndarray) -> np.ndarray:
    lo, hi = float(x.min()), float(x.max())
    return (x - lo) / (hi - lo) if hi > lo else np.zeros_like(x)


def feature_blocks(skel: np.ndarray, layout: JointLayout, features: str, order: str) -> list[np.ndarray]:
    """The selected features of one normalised skeleton, each scaled to [0, 1]:
    ``T x V' x 3`` for p/v, ``T x n_angles`` for a/A."""
    rows = np.asarray(layout.tssi_order) if order == "tssi" else np.arange(layout.n_joints)
    out = []
    ang = None
    for f in features:
        if f in "pv":
            x = skel if f == "p" else _rate(skel)
            out.append(_scaled(x[:, rows]))
        else:
            ang = angles(skel, layout) if ang is None else ang
            out.append(_scaled(ang if f == "a" else _rate(ang)))
    return out


def _encode(block: np.ndarray, encoding: str) -> np.ndarray:
    """One scaled feature block -> rows x T x 3 in [0, 1]."""
    if block.ndim == 2:  # scalar feature: one grey row each
        return np.repeat(block.T[:, :, None], 3, axis=2)
    if encoding == "RGB":
        return block.transpose(1, 0, 2)
    if encoding == "grayC":
        rows = block.transpose(2, 1, 0).reshape(-1, block.shape[0])  # x_1..x_n, y_1..y_n, z_1..z_n
    elif encoding == "grayJ":
        rows = block.transpose(1, 2, 0).reshape(-1, block.shape[0])  # x_1, y_1, z_1, ..., z_n
    else:
        raise ValueError(f"encoding must be one of {ENCODINGS}, not {encoding!r}")
    return np.repeat(rows[:, :, None], 3, axis=2)


def _check(features: str, encoding: str, order: str, second: str) -> None:
    if not features or any(f not in FEATURES for f in features) or len(set(features)) != len(features):
        raise ValueError(f"features must be distinct letters of {FEATURES!r}, got {features!r}")
    if encoding not in ENCODINGS:
        raise ValueError(f"encoding must be one of {ENCODINGS}, not {encoding!r}")
    if order not in ORDERS:
        raise ValueError(f"order must be one of {ORDERS}, not {order!r}")
    if second not in SECOND:
        raise ValueError(f"second must be one of {SECOND}, not {second!r}")


def skeleton_image(skel: np.ndarray, layout: JointLayout, *, normalization: str, features: str,
                   encoding: str, k: int, order: str, sparse_height: int) -> np.ndarray:
    """The image of one ``T x V x 3`` skeleton sequence, floats in [0, 1] (sparse: uint8)."""
    blocks = feature_blocks(normalize(skel, layout, normalization), layout, features, order)
    if encoding == "sparse":
        signals = np.concatenate([b.reshape(b.shape[0], -1) for b in blocks], axis=1)
        img = rasterize(signals, sparse_height, signals.shape[0], signal_colors(signals.shape[1]))
        return np.tile(img, (k, 1, 1))
    img = np.concatenate([_encode(b, encoding) for b in blocks], axis=0)
    return np.tile(img, (k, 1, 1))


def render(sample: Sample, *, normalization: str = "nRM", features: str = "pva", encoding: str = "RGB",
           k: int = 3, order: str = "tssi", second: str = "none", width: int | None = None,
           sparse_height: int = 420) -> np.ndarray:
    """The segmentation representation of a skeleton sample, ``H x T x 3`` uint8 (see module doc).

    The defaults are the best single-skeleton representation of Table 6.3, nRM TSSI 3 x RGB pva.
    """
    _check(features, encoding, order, second)
    k = check_size("k", k, False)
    width = check_size("width", width)
    if not sample.layout:
        raise ValueError(f"{sample.name}: the segmentation representations need a joint layout")
    layout = get_layout(sample.layout)
    x = skeleton_array(sample)  # M T V 3
    if width is not None:
        x = resample(x, width, axis=1)
    opts = dict(normalization=normalization, features=features, encoding=encoding, k=k, order=order,
                sparse_height=sparse_height)
    images = [skeleton_image(x[0], layout, **opts)]
    if second != "none":
        present = x.shape[0] > 1 and np.any(x[1])
        if present:
            images.append(skeleton_image(x[1], layout, **opts))
        elif second == "both":
            images.append(np.zeros_like(images[0]) if encoding != "sparse"
                          else np.full_like(images[0], 255))
        else:  # hybrid: copy the first skeleton where there is no second one
            images.append(images[0])
    img = np.concatenate(images, axis=0)
    return img if img.dtype == np.uint8 else to_uint8(img)


def height(layout: str | JointLayout, *, features: str = "pva", encoding: str = "RGB", k: int = 3,
           order: str = "tssi", second: str = "none", sparse_height: int = 420) -> int:
    """The image height of a combination, computed from the layout (no rendering)."""
    _check(features, encoding, order, second)
    layout = get_layout(layout) if isinstance(layout, str) else layout
    if encoding == "sparse":
        per = sparse_height
    else:
        joints = len(layout.tssi_order) if order == "tssi" else layout.n_joints
        vec = joints if encoding == "RGB" else 3 * joints
        per = sum(vec if f in "pv" else len(angle_triples(layout.name)) for f in features)
    return per * k * (1 if second == "none" else 2)
