"""A kinematic human body for the SYNTHETIC skeleton generators (not a model of any real dataset).

The body is a tree over the 25 Kinect-v2 joints of :data:`thesis_lib.data.layouts.NTU25` (its
``parents``). Rest-pose joint positions are fractions of body height from the segment
proportions of Drillis & Contini (1966, as tabulated by Winter, *Biomechanics and Motor Control
of Human Movement*, Fig. 4.1): upper arm 0.186 H, forearm 0.146 H, hand 0.108 H, thigh 0.245 H,
shank 0.246 H, shoulder height 0.818 H, biacromial width 0.259 H. Other layouts (Kinect v1, 20
joints) are read off the same body by joint name (:data:`ALIASES`), so both layouts share one
kinematic model and every layout bone is a rigid segment.

Body frame: ``x`` the person's right, ``y`` up, ``z`` the person's back (forward is ``-z``); the
origin is on the floor. In the rest pose every joint frame is aligned with the body frame, so a
local rotation about ``x`` raises a hanging arm forward. Forward kinematics (:func:`forward_kinematics`)
is vectorised over frames: the global rotation of each driven joint is one batched matrix
product, and all positions follow from one product with the tree's ancestor matrix.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..layouts import NTU25, JointLayout, get_layout

#: Rest pose, joint -> (x, y, z) as fractions of body height, right side (left is mirrored in x).
_REST_RIGHT = {
    "spine_base": (0.0, 0.530, 0.0),
    "spine_mid": (0.0, 0.640, 0.0),
    "spine_shoulder": (0.0, 0.800, 0.0),
    "neck": (0.0, 0.845, 0.0),
    "head": (0.0, 0.915, 0.0),
    "shoulder_right": (0.120, 0.805, 0.0),
    "elbow_right": (0.135, 0.620, 0.0),
    "wrist_right": (0.145, 0.475, 0.0),
    "hand_right": (0.148, 0.432, -0.005),
    "hand_tip_right": (0.150, 0.380, -0.010),
    "thumb_right": (0.130, 0.425, -0.035),
    "hip_right": (0.050, 0.520, 0.0),
    "knee_right": (0.055, 0.285, -0.005),
    "ankle_right": (0.055, 0.040, 0.010),
    "foot_right": (0.060, 0.010, -0.085),
}


def _rest_fractions() -> np.ndarray:
    rest = np.zeros((NTU25.n_joints, 3))
    for j, name in enumerate(NTU25.joints):
        if name in _REST_RIGHT:
            rest[j] = _REST_RIGHT[name]
        else:  # a left joint: mirror its right twin
            x, y, z = _REST_RIGHT[name.replace("_left", "_right")]
            rest[j] = (-x, y, z)
    return rest


#: Canonical rest pose, (25, 3), fractions of body height.
REST_POSE = _rest_fractions()

#: Kinect v1 joint names that are a differently named NTU25 joint.
ALIASES = {"shoulder_center": "spine_shoulder", "spine": "spine_mid", "hip_center": "spine_base"}

#: Segment groups whose length a subject may scale together (left and right alike).
SEGMENT_GROUPS = {
    "torso": ("spine_mid", "spine_shoulder", "neck", "head"),
    "shoulders": ("shoulder_left", "shoulder_right", "hip_left", "hip_right"),
    "upper_arm": ("elbow_left", "elbow_right"),
    "forearm": ("wrist_left", "wrist_right", "hand_left", "hand_right", "hand_tip_left",
                "hand_tip_right", "thumb_left", "thumb_right"),
    "thigh": ("knee_left", "knee_right"),
    "shank": ("ankle_left", "ankle_right", "foot_left", "foot_right"),
}

#: Joints that carry a local rotation (the rest of the tree is rigid with its parent).
DRIVEN_JOINTS = ("spine_mid", "neck", "shoulder_right", "elbow_right", "wrist_right", "shoulder_left",
                 "elbow_left", "wrist_left", "hip_right", "knee_right", "hip_left", "knee_left")

FEET = tuple(NTU25.index(n) for n in ("ankle_left", "foot_left", "ankle_right", "foot_right"))


def layout_joint_indices(layout: str | JointLayout) -> np.ndarray:
    """Indices into the canonical NTU25 body of each joint of ``layout`` (by name, via :data:`ALIASES`)."""
    layout = get_layout(layout) if isinstance(layout, str) else layout
    try:
        return np.array([NTU25.index(ALIASES.get(n, n)) for n in layout.joints])
    except ValueError as err:
        raise ValueError(f"layout {layout.name!r} has a joint the synthetic body lacks: {err}") from None


def body_offsets(height_m: float, segment_scale: dict[str, float] | None = None) -> np.ndarray:
    """Bone vectors ``rest[j] - rest[parent[j]]`` in metres, (25, 3); the root's is its rest position."""
    rest = REST_POSE * height_m
    parents = np.array(NTU25.parents)
    offsets = rest.copy()
    has_parent = parents >= 0
    offsets[has_parent] = rest[has_parent] - rest[parents[has_parent]]
    for group, factor in (segment_scale or {}).items():
        offsets[[NTU25.index(n) for n in SEGMENT_GROUPS[group]]] *= factor
    return offsets


def rotation_yxz(ax: np.ndarray, ay: np.ndarray, az: np.ndarray) -> np.ndarray:
    """``R_y(ay) @ R_x(ax) @ R_z(az)`` for arrays of angles (radians) -> (..., 3, 3)."""
    cx, sx, cy, sy, cz, sz = np.cos(ax), np.sin(ax), np.cos(ay), np.sin(ay), np.cos(az), np.sin(az)
    r = np.empty(np.shape(ax) + (3, 3))
    r[..., 0, 0] = cy * cz + sy * sx * sz
    r[..., 0, 1] = sy * sx * cz - cy * sz
    r[..., 0, 2] = sy * cx
    r[..., 1, 0] = cx * sz
    r[..., 1, 1] = cx * cz
    r[..., 1, 2] = -sx
    r[..., 2, 0] = cy * sx * sz - sy * cz
    r[..., 2, 1] = sy * sz + cy * sx * cz
    r[..., 2, 2] = cy * cx
    return r


def rotation_y(angle: np.ndarray | float) -> np.ndarray:
    """Rotation about the vertical axis, (..., 3, 3)."""
    zero = np.zeros_like(np.asarray(angle, dtype=float))
    return rotation_yxz(zero, np.asarray(angle, dtype=float), zero)


def rotation_x(angle: np.ndarray | float) -> np.ndarray:
    zero = np.zeros_like(np.asarray(angle, dtype=float))
    return rotation_yxz(np.asarray(angle, dtype=float), zero, zero)


@dataclass(frozen=True)
class _Tree:
    """Precomputed index arrays of the canonical tree (built once)."""

    order: tuple[int, ...]  # driven joints, parents before children
    driven_parent_slot: tuple[int, ...]  # slot of each driven joint's parent rotation (0 = root)
    bone_slot: np.ndarray  # (25,) slot of the rotation that orients bone parent->j
    joint_slot: np.ndarray  # (25,) slot of the rotation of each joint's own frame
    ancestors: np.ndarray  # (25, 25) A[j, k] = 1 if bone k lies on the path root -> j


@lru_cache(maxsize=1)
def _tree() -> _Tree:
    parents = NTU25.parents
    driven = [NTU25.index(n) for n in DRIVEN_JOINTS]

    def depth(j: int) -> int:
        return 0 if parents[j] < 0 else 1 + depth(parents[j])

    order = sorted(driven, key=depth)
    # slot 0 is the root rotation; slot 1 + k the global rotation of order[k]
    slot_of_joint = {NTU25.parents.index(-1): 0}
    slot_of_joint.update({j: 1 + k for k, j in enumerate(order)})

    def source_slot(j: int) -> int:  # the rotation a joint's own frame carries
        while j not in slot_of_joint:
            j = parents[j]
        return slot_of_joint[j]

    bone_slot = np.array([source_slot(parents[j]) if parents[j] >= 0 else 0 for j in range(len(parents))])
    ancestors = np.zeros((len(parents), len(parents)))
    for j in range(len(parents)):
        k = j
        while parents[k] >= 0:
            ancestors[j, k] = 1.0
            k = parents[k]
    joint_slot = np.array([source_slot(j) for j in range(len(parents))])
    return _Tree(tuple(order), tuple(source_slot(parents[j]) for j in order), bone_slot, joint_slot, ancestors)


def driven_order() -> tuple[str, ...]:
    """Names of the driven joints in the order :func:`forward_kinematics` expects their rotations."""
    return tuple(NTU25.joints[j] for j in _tree().order)


def forward_kinematics(offsets: np.ndarray, local: np.ndarray, root_rot: np.ndarray,
                       root_pos: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Joint positions of the canonical body over frames.

    ``offsets`` (25, 3) bone vectors (:func:`body_offsets`); ``local`` (T, D, 3, 3) local rotations of
    the driven joints in :func:`driven_order`; ``root_rot`` (T, 3, 3) and ``root_pos`` (T, 3) the
    pelvis (``spine_base``) pose in the world. Returns positions (T, 25, 3) and the rotation slots
    (T, 1 + D, 3, 3): slot 0 the root, slot ``1 + k`` the global rotation of driven joint ``k``.
    """
    tree = _tree()
    t = root_pos.shape[0]
    slots = np.empty((t, 1 + len(tree.order), 3, 3))
    slots[:, 0] = root_rot
    for k, parent_slot in enumerate(tree.driven_parent_slot):
        np.matmul(slots[:, parent_slot], local[:, k], out=slots[:, 1 + k])
    bones = np.einsum("tvab,vb->tva", slots[:, tree.bone_slot], offsets)
    bones[:, NTU25.parents.index(-1)] = 0.0
    positions = root_pos[:, None, :] + np.einsum("jk,tkc->tjc", tree.ancestors, bones)
    return positions, slots


def slot_of(joint: str) -> int:
    """The rotation slot (see :func:`forward_kinematics`) of ``joint``'s frame (the segment below it)."""
    return int(_tree().joint_slot[NTU25.index(joint)])
