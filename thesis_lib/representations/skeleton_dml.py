"""The Skeleton-DML representation (thesis §5.4.2, Figs. 5.5/5.6; Memmesheimer et al., IROS 2021).

"In contrast to [SL-DML] the joint space is not projected to the color channels but unfolded per
axis separately ... Our Skeleton-DML representation groups x-, y-, z- joint values locally in M/3
blocks per axis and assembles them into the final image representation. All axis blocks are laid
out aside." (Fig. 5.6.)

For a sequence of ``M`` frames (``M`` a multiple of 3) and ``N`` rows (joints), the image is
``N x M x 3`` with three blocks of ``M/3`` columns side by side: the x block, the y block, the z
block. Inside the block of axis ``a``, pixel ``(j, i)`` holds that axis's values of joint ``j`` at
frames ``3i, 3i+1, 3i+2`` in its R, G, B channels: the joint's whole x trajectory is grouped
locally, then its y, then its z trajectory. This is what the public code's
``reshape((joints, 3, frames) -> (joints, frames, 3))`` does; we pad the sequence to a multiple
of three frames (repeating the last frame) so that no pixel mixes two axes. The image is scaled to
[0, 1] over the whole image, like the dense representation, and is invertible the same way.
"""

from __future__ import annotations

import numpy as np

from thesis_lib.data.sample import Sample

from ._common import check_size, joint_order, minmax, point_sequence, resample
from .dense import finish


def block_layout(points: np.ndarray) -> np.ndarray:
    """``T x N x 3`` points (``T`` a multiple of 3) -> ``N x T x 3`` Skeleton-DML array (unscaled)."""
    t, n, _ = points.shape
    if t % 3:
        raise ValueError(f"the number of frames must be a multiple of 3, got {t}")
    per_axis = points.transpose(1, 2, 0)  # N x 3(axis) x T
    # (N, axis, T) -> (N, axis, T/3, 3): three consecutive frames of one axis fill one pixel
    return per_axis.reshape(n, 3 * (t // 3), 3)


def unblock(image: np.ndarray) -> np.ndarray:
    """Inverse of :func:`block_layout`: ``N x T x 3`` -> ``T x N x 3``."""
    n, t, _ = image.shape
    return image.reshape(n, 3, t).transpose(2, 0, 1)


def render(sample: Sample, *, length: int | None = None, order: str = "file", dtype: str = "uint8") -> np.ndarray:
    """The Skeleton-DML image, ``N x L x 3``: ``L = length`` frames (resampled; a multiple of 3)
    or, by default, the frames padded to the next multiple of 3."""
    length = check_size("length", length)
    pts = point_sequence(sample)[:, joint_order(sample, order)]
    if length is None:
        pad = (-pts.shape[0]) % 3
        if pad:
            pts = np.concatenate([pts, np.repeat(pts[-1:], pad, axis=0)], axis=0)
    else:
        if length % 3:
            raise ValueError(f"length must be a multiple of 3, got {length}")
        pts = resample(pts, length, axis=0)
    unit, _, _ = minmax(block_layout(pts))
    return finish(unit, dtype)
