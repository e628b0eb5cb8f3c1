"""Augmentation in image space, AIS (thesis §3.3.5; Table 5.9's "Rot").

"Stretching the width describes the same action but executed in a different speed, while
perspective changes or rotations can synthesize slightly different executions." Each transform
keeps the image size, fills uncovered pixels with ``fill`` (255 for the white background of the
sparse images, 0 for the dense ones) and is drawn from a :class:`numpy.random.Generator`, so a
torch ``Dataset`` can augment per sample reproducibly::

    ais = AIS(fill=255)
    def __getitem__(self, i):
        rng = np.random.default_rng([self.seed, self.epoch, i])
        return ais(self.cache[i], rng)

OpenCV does the warping (``warpAffine``/``warpPerspective``/``resize``); images are uint8 or float
``H x W x C``.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

_INTERP = {"nearest": cv2.INTER_NEAREST, "linear": cv2.INTER_LINEAR}


def _border(image: np.ndarray, fill: float):
    return (fill,) * (image.shape[2] if image.ndim == 3 else 1)


def rotate(image: np.ndarray, degrees: float, fill: float = 0, interpolation: str = "linear") -> np.ndarray:
    """Rotate about the image centre by ``degrees`` (counter-clockwise), same size."""
    h, w = image.shape[:2]
    m = cv2.getRotationMatrix2D(((w - 1) / 2.0, (h - 1) / 2.0), float(degrees), 1.0)
    return cv2.warpAffine(image, m, (w, h), flags=_INTERP[interpolation], borderMode=cv2.BORDER_CONSTANT,
                          borderValue=_border(image, fill))


def stretch_width(image: np.ndarray, factor: float, fill: float = 0, interpolation: str = "linear") -> np.ndarray:
    """Stretch time by ``factor`` (>1: slower execution) about the left edge (the sequence start):
    the stretched image is cropped, a compressed one padded on the right with ``fill``."""
    h, w = image.shape[:2]
    new_w = max(1, int(round(w * float(factor))))
    out = cv2.resize(image, (new_w, h), interpolation=_INTERP[interpolation])
    if out.ndim == 2 and image.ndim == 3:
        out = out[:, :, None]
    if new_w >= w:
        return np.ascontiguousarray(out[:, :w])
    pad = np.full((h, w - new_w) + image.shape[2:], fill, dtype=image.dtype)
    return np.concatenate([out, pad], axis=1)


def perspective(image: np.ndarray, corner_shift: np.ndarray, fill: float = 0,
                interpolation: str = "linear") -> np.ndarray:
    """Warp so that the four corners (TL, TR, BR, BL) move by ``corner_shift`` (4 x 2, in pixels)."""
    h, w = image.shape[:2]
    src = np.float32([[0, 0], [w - 1, 0], [w - 1, h - 1], [0, h - 1]])
    dst = (src + np.asarray(corner_shift, dtype=np.float32)).astype(np.float32)
    m = cv2.getPerspectiveTransform(src, dst)
    return cv2.warpPerspective(image, m, (w, h), flags=_INTERP[interpolation], borderMode=cv2.BORDER_CONSTANT,
                               borderValue=_border(image, fill))


@dataclass(frozen=True)
class AIS:
    """Random rotation (uniform in ±``max_rotation`` degrees, 5 in the thesis), width stretch
    (uniform factor in [1 - ``stretch``, 1 + ``stretch``]) and perspective (each corner moved by up to
    ``perspective`` x the image size), each applied with probability ``p``. Set a magnitude to 0 to
    switch that transform off."""

    max_rotation: float = 5.0
    stretch: float = 0.2
    perspective: float = 0.05
    p: float = 0.5
    fill: float = 0
    interpolation: str = "linear"

    def __call__(self, image: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        if not isinstance(rng, np.random.Generator):
            raise TypeError("AIS needs a numpy.random.Generator (e.g. np.random.default_rng([seed, index]))")
        # draw every random number whether or not it is used, so one transform's switch does not
        # change the others' draws
        apply = rng.random(3) < self.p
        angle = rng.uniform(-self.max_rotation, self.max_rotation)
        factor = rng.uniform(1.0 - self.stretch, 1.0 + self.stretch)
        h, w = image.shape[:2]
        shift = rng.uniform(-1.0, 1.0, size=(4, 2)) * self.perspective * np.array([w, h])
        out = image
        if apply[0] and self.stretch > 0:
            out = stretch_width(out, factor, self.fill, self.interpolation)
        if apply[1] and self.perspective > 0:
            out = perspective(out, shift, self.fill, self.interpolation)
        if apply[2] and self.max_rotation > 0:
            out = rotate(out, angle, self.fill, self.interpolation)
        return out
