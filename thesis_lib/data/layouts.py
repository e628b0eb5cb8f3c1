"""Joint layouts and skeleton graphs.

Each layout names its joints and gives each joint's parent (``-1`` for the root), zero-based.
Edges, adjacency and the TSSI order (Yang et al. 2019: a depth-first traversal that revisits a
joint on the way back, so neighbouring rows are connected body parts) are derived from the
parents, never typed twice.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np


@dataclass(frozen=True)
class JointLayout:
    name: str
    joints: tuple[str, ...]
    parents: tuple[int, ...]
    root: int  # where the TSSI traversal starts ("the lower chest" in Yang et al.)

    def __post_init__(self):
        if len(self.joints) != len(self.parents):
            raise ValueError(f"{self.name}: {len(self.joints)} joints but {len(self.parents)} parents")

    @property
    def n_joints(self) -> int:
        return len(self.joints)

    def index(self, joint: str) -> int:
        return self.joints.index(joint)

    @cached_property
    def edges(self) -> tuple[tuple[int, int], ...]:
        """(child, parent) pairs, zero-based."""
        return tuple((j, p) for j, p in enumerate(self.parents) if p >= 0)

    @cached_property
    def neighbours(self) -> tuple[tuple[int, ...], ...]:
        nb: list[list[int]] = [[] for _ in self.joints]
        for a, b in self.edges:
            nb[a].append(b)
            nb[b].append(a)
        return tuple(tuple(sorted(n)) for n in nb)

    def adjacency(self, self_loops: bool = False) -> np.ndarray:
        """Symmetric V x V adjacency matrix of the skeleton graph."""
        a = np.zeros((self.n_joints, self.n_joints), dtype=np.float32)
        for i, j in self.edges:
            a[i, j] = a[j, i] = 1.0
        if self_loops:
            a += np.eye(self.n_joints, dtype=np.float32)
        return a

    @cached_property
    def tssi_order(self) -> tuple[int, ...]:
        """Tree Structure Skeleton Image order: depth-first from ``root``, joints repeated on the way back."""
        order: list[int] = []

        def visit(j: int, came_from: int) -> None:
            order.append(j)
            for n in self.neighbours[j]:
                if n != came_from:
                    visit(n, j)
                    order.append(j)

        visit(self.root, -1)
        return tuple(order)


def _layout(name: str, spec: list[tuple[str, str | None]], root: str) -> JointLayout:
    names = [n for n, _ in spec]
    parents = [names.index(p) if p else -1 for _, p in spec]
    return JointLayout(name, tuple(names), tuple(parents), names.index(root))


#: Kinect v2 / NTU RGB+D / PKU-MMD, 25 joints, in the file order (1-based ids in comments).
NTU25 = _layout("ntu25", [
    ("spine_base", None),  # 1
    ("spine_mid", "spine_base"),  # 2
    ("neck", "spine_shoulder"),  # 3
    ("head", "neck"),  # 4
    ("shoulder_left", "spine_shoulder"),  # 5
    ("elbow_left", "shoulder_left"),  # 6
    ("wrist_left", "elbow_left"),  # 7
    ("hand_left", "wrist_left"),  # 8
    ("shoulder_right", "spine_shoulder"),  # 9
    ("elbow_right", "shoulder_right"),  # 10
    ("wrist_right", "elbow_right"),  # 11
    ("hand_right", "wrist_right"),  # 12
    ("hip_left", "spine_base"),  # 13
    ("knee_left", "hip_left"),  # 14
    ("ankle_left", "knee_left"),  # 15
    ("foot_left", "ankle_left"),  # 16
    ("hip_right", "spine_base"),  # 17
    ("knee_right", "hip_right"),  # 18
    ("ankle_right", "knee_right"),  # 19
    ("foot_right", "ankle_right"),  # 20
    ("spine_shoulder", "spine_mid"),  # 21
    ("hand_tip_left", "hand_left"),  # 22
    ("thumb_left", "hand_left"),  # 23
    ("hand_tip_right", "hand_right"),  # 24
    ("thumb_right", "hand_right"),  # 25
], root="spine_mid")

#: Kinect v1, 20 joints, in UTD-MHAD's order (Skeleton_joint_order.txt).
KINECT_V1_20 = _layout("kinect_v1_20", [
    ("head", "shoulder_center"),  # 1
    ("shoulder_center", "spine"),  # 2
    ("spine", "hip_center"),  # 3
    ("hip_center", None),  # 4
    ("shoulder_left", "shoulder_center"),  # 5
    ("elbow_left", "shoulder_left"),  # 6
    ("wrist_left", "elbow_left"),  # 7
    ("hand_left", "wrist_left"),  # 8
    ("shoulder_right", "shoulder_center"),  # 9
    ("elbow_right", "shoulder_right"),  # 10
    ("wrist_right", "elbow_right"),  # 11
    ("hand_right", "wrist_right"),  # 12
    ("hip_left", "hip_center"),  # 13
    ("knee_left", "hip_left"),  # 14
    ("ankle_left", "knee_left"),  # 15
    ("foot_left", "ankle_left"),  # 16
    ("hip_right", "hip_center"),  # 17
    ("knee_right", "hip_right"),  # 18
    ("ankle_right", "knee_right"),  # 19
    ("foot_right", "ankle_right"),  # 20
], root="spine")

#: OpenPose COCO-18 (Kinetics-400 skeletons of ST-GCN).
COCO18 = _layout("coco18", [
    ("nose", "neck"), ("neck", None),
    ("shoulder_right", "neck"), ("elbow_right", "shoulder_right"), ("wrist_right", "elbow_right"),
    ("shoulder_left", "neck"), ("elbow_left", "shoulder_left"), ("wrist_left", "elbow_left"),
    ("hip_right", "neck"), ("knee_right", "hip_right"), ("ankle_right", "knee_right"),
    ("hip_left", "neck"), ("knee_left", "hip_left"), ("ankle_left", "knee_left"),
    ("eye_right", "nose"), ("eye_left", "nose"), ("ear_right", "eye_right"), ("ear_left", "eye_left"),
], root="neck")

LAYOUTS = {layout.name: layout for layout in (NTU25, KINECT_V1_20, COCO18)}


def get_layout(name: str) -> JointLayout:
    try:
        return LAYOUTS[name]
    except KeyError:
        raise KeyError(f"unknown joint layout {name!r}; known: {sorted(LAYOUTS)}") from None
