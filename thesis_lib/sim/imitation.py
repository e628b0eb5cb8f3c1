"""The Simitate baseline (thesis Sec. 7.4.3): imitation by inverse kinematics, and the place task
of the effect metric.

**Placement and the reach mapping rule.** The thesis places the robots "in front of the table in
a similar position as the RGB-D camera was placed". Here (:func:`place_robot`):

1. the robot faces the demonstration along the camera's horizontal viewing direction ``u``
   (the optical z axis projected on the floor), its base starting below the camera;
2. a fixed arm (``mount="pedestal"``) is raised so that its shoulder is at the median height of
   the trajectory (at most ``max_pedestal``); TIAGo stands on the floor and starts with its
   torso lifted towards that height (within the joint's limits; IK may still move it);
3. the base then moves along ``u`` by the signed distance ``d`` that keeps every inlier point
   as close as possible to the comfortable distance ``rho * reach`` from the shoulder (the
   workspace is a shell: points too close to the shoulder are as unreachable as points too
   far): ``d = argmin_d max_i | |p_i - s(d)| - rho * reach |``, on a 1 mm grid. Inliers are
   the points within ``median + 3 MAD`` of the trajectory's median point, so that keypoint
   outliers (no depth) do not move the robot. The placement is computed once per sequence from
   the keypoint estimate, and used for both KP and GT input ("the same initial setup");
4. a target still outside the sphere of radius ``reach`` (the sampled workspace radius, see
   :meth:`Robot.reach`) about the shoulder is moved radially onto it (:func:`clamp_to_reach`): the closest point the stretched arm could aim at.

Rules 1-3 move the robot, never the trajectory, so the end effector is compared with the
ground-truth hand in the world frame without alignment; rule 4 changes only unreachable targets.

**Timing.** :func:`imitate` is driven by time stamps: at each control stamp (default: the input's
own stamps) the robot is commanded to the most recent observation at or before that time
(zero-order hold), IK warm-starts from the previous joints, and the end effector is recorded
with that stamp; the residual ``|FK(q) - target|`` is kept either way.

**IK** (``ik=``, :data:`IK_MODES`):
- ``"converged"`` (default): :meth:`Robot.solve_ik`, iterated until the residual is below
  ``tolerance`` or stops improving (with a retry from the rest pose); GT input then follows the
  hand to ~1e-5 m wherever it is reachable.
- ``"single_call"``: the published baseline script's behaviour (``simitate/simitate_bullet.py``
  of raphaelmemmesheimer/simitate): per frame one ``calculateInverseKinematics`` call from the
  current joints, with the joint limits, ranges and the fixed rest pose as null-space target and
  PyBullet's default iteration count and threshold, the solution applied without a residual
  check or retry. Its GT residuals are part of what Table 7.3's GT rows (0.024-0.036 m) measure
  besides the robot's reach. One deviation: the arm joints are clamped to their limits, as in
  ``"converged"`` (PyBullet's limits are soft; TIAGo's torso would otherwise leave its range).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from . import quiet  # noqa: F401  (imports pybullet without its banner)
import pybullet as pb
from scipy.optimize import minimize_scalar

from .robots import Robot
from .scene import add_box, body_pose, build_testbed, direct_client, set_pose, TABLE_HEIGHT


@dataclass(frozen=True)
class Placement:
    base_position: np.ndarray
    base_yaw: float
    shoulder: np.ndarray
    reach: float  # workspace radius about the shoulder, used by rule 4
    max_distance: float  # largest shoulder-to-inlier distance after placement
    standoff: float  # d: metres moved from below the camera towards the demonstration
    pedestal: float
    n_inliers: int


def robust_inliers(points: np.ndarray, k: float = 3.0) -> np.ndarray:
    """Points within ``median + k * MAD`` of the component-wise median point."""
    p = np.asarray(points, float)
    d = np.linalg.norm(p - np.median(p, axis=0), axis=1)
    mad = np.median(np.abs(d - np.median(d)))
    return d <= np.median(d) + k * max(mad, 1e-6)


def standoff_distance(points: np.ndarray, s0: np.ndarray, u: np.ndarray, preferred: float,
                      step: float = 0.001) -> float:
    """Rule 3: ``argmin_d max_i | |p_i - (s0 + d u)| - preferred |`` on a grid of ``step`` m."""
    w = np.asarray(points, float) - s0
    wu = w @ u
    grid = np.arange(wu.min() - 2 * preferred, wu.max() + step, step)
    dist = np.linalg.norm(w[None] - grid[:, None, None] * u, axis=2)  # (grid, points)
    return float(grid[np.argmin(np.abs(dist - preferred).max(axis=1))])


def place_robot(robot: Robot, camera_pose: np.ndarray, points: np.ndarray, rho: float = 0.6) -> Placement:
    """Place ``robot`` by rules 1-3 of the module docstring and move its base there."""
    u = np.array([camera_pose[0, 2], camera_pose[1, 2], 0.0])
    if np.linalg.norm(u) < 1e-6:
        raise ValueError("the camera looks straight down: no horizontal viewing direction")
    u /= np.linalg.norm(u)
    yaw = float(np.arctan2(u[1], u[0]))
    pts = np.asarray(points, float)
    pts = pts[np.all(np.isfinite(pts), axis=1)]
    inl = robust_inliers(pts)
    # shoulder offset in the base frame, measured with the base at the origin and yaw 0
    robot.move_base(np.zeros(3), 0.0)
    robot.set_joints(robot.rest)
    s_base = robot.shoulder()
    pedestal = 0.0
    if robot.spec.lift_joint is not None:
        j = robot.joint_index[robot.spec.lift_joint]
        robot.rest[j] = float(np.clip(robot.rest[j] + np.median(pts[inl, 2]) - s_base[2], robot.lower[j], robot.upper[j]))
        robot.set_joints(robot.rest)
        s_base = robot.shoulder()
    if robot.spec.mount == "pedestal":
        pedestal = float(np.clip(np.median(pts[inl, 2]) - s_base[2], 0.0, robot.spec.max_pedestal))
    c, s = np.cos(yaw), np.sin(yaw)
    s_world = np.array([c * s_base[0] - s * s_base[1], s * s_base[0] + c * s_base[1], s_base[2]])
    base0 = np.array([camera_pose[0, 3], camera_pose[1, 3], pedestal])
    d = standoff_distance(pts[inl], base0 + s_world, u, rho * robot.reach())
    base = base0 + d * u
    robot.move_base(base, yaw)
    shoulder = base + s_world
    far = float(np.linalg.norm(pts[inl] - shoulder, axis=1).max())
    return Placement(base, yaw, shoulder, robot.reach(), far, d, pedestal, int(inl.sum()))


def clamp_to_reach(points: np.ndarray, shoulder: np.ndarray, radius: float) -> tuple[np.ndarray, np.ndarray]:
    """Rule 4: points further than ``radius`` from the shoulder moved radially onto the sphere.
    Returns the mapped points and the mask of moved ones."""
    p = np.asarray(points, float)
    v = p - shoulder
    dist = np.linalg.norm(v, axis=1)
    far = dist > radius
    out = p.copy()
    out[far] = shoulder + v[far] * (radius / dist[far])[:, None]
    return out, far


@dataclass(frozen=True)
class Imitation:
    """The robot's execution: end-effector positions at the control stamps."""

    stamps: np.ndarray
    ee_positions: np.ndarray
    targets: np.ndarray  # the commanded (mapped) targets
    residuals: np.ndarray  # |FK(q) - target| after IK, metres
    rounds: np.ndarray  # IK rounds used per step
    clamped: np.ndarray  # targets moved by rule 4
    joints: np.ndarray


def hold_index(stamps: np.ndarray, control_stamps: np.ndarray) -> np.ndarray:
    """Index of the most recent observation at or before each control stamp (-1 before the first)."""
    return np.searchsorted(np.asarray(stamps), np.asarray(control_stamps), side="right") - 1


#: IK behaviours of :func:`imitate` (module docstring): ours, and the published script's.
IK_MODES = ("converged", "single_call")


def single_ik_call(robot: Robot, target: np.ndarray, *, rest_poses=None, joint_ranges=None,
                   null_space: bool = True) -> tuple[np.ndarray, float]:
    """The published script's IK step: one PyBullet IK call from the robot's current joints.

    Limits, ranges and the rest pose (the null-space target) as in the published configs: by
    default the robot's rest pose and its joints' true ranges; ``rest_poses`` / ``joint_ranges``
    (one value per movable joint) replace them, and ``null_space=False`` passes none of the three
    (PyBullet's plain solver). PyBullet's default ``maxNumIterations``/``residualThreshold``; the arm
    joints of the solution are applied, clamped to their limits. Returns ``(q, residual)``; a
    failed call keeps the joints (and is counted in ``robot.ik_failures``).
    """
    q = robot.joints()
    mov = robot.movable
    kw = {}
    if null_space:
        ranges = robot.upper[mov] - robot.lower[mov] if joint_ranges is None else joint_ranges
        rest = robot.rest[mov] if rest_poses is None else rest_poses
        kw = dict(lowerLimits=robot.lower[mov].tolist(), upperLimits=robot.upper[mov].tolist(),
                  jointRanges=[float(v) for v in ranges], restPoses=[float(v) for v in rest])
    try:
        sol = np.asarray(pb.calculateInverseKinematics(
            robot.body, robot.ee, [float(v) for v in target], physicsClientId=robot.client, **kw))
    except pb.error:
        sol = None
    if sol is None or not np.all(np.isfinite(sol)):
        robot.ik_failures += 1
    else:
        q_all = q.copy()
        q_all[mov] = sol
        # joints outside the arm stay where they are (at rest); the limits are hard here
        q[robot.arm] = np.clip(q_all[robot.arm], robot.lower[robot.arm], robot.upper[robot.arm])
        robot.set_joints(q)
    return q, float(np.linalg.norm(robot.ee_pose()[:3, 3] - target))


def imitate(robot: Robot, stamps: np.ndarray, positions: np.ndarray, placement: Placement, *,
            control_stamps: np.ndarray | None = None, iterations: int = 50, tolerance: float = 1e-4,
            ik: str = "converged") -> Imitation:
    """Follow a timestamped position trajectory with the end effector by IK.

    ``ik="converged"`` iterates IK (at most ``iterations`` rounds, to ``tolerance``);
    ``ik="single_call"`` makes the published script's one call per control stamp (the two
    numbers are then unused, ``rounds`` is 1).
    """
    if ik not in IK_MODES:
        raise ValueError(f"ik must be one of {IK_MODES}, got {ik!r}")
    stamps = np.asarray(stamps, float)
    pos = np.asarray(positions, float)
    ok = np.all(np.isfinite(pos), axis=1)
    stamps, pos = stamps[ok], pos[ok]
    control = stamps if control_stamps is None else np.asarray(control_stamps, float)
    idx = hold_index(stamps, control)
    keep = idx >= 0
    control, idx = control[keep], idx[keep]
    targets, clamped = clamp_to_reach(pos[idx], placement.shoulder, placement.reach)
    q = robot.rest.copy()
    robot.set_joints(q)
    ee = np.zeros((len(control), 3))
    res = np.zeros(len(control))
    rounds = np.zeros(len(control), int)
    joints = np.zeros((len(control), len(q)))
    for k, target in enumerate(targets):
        if ik == "single_call":
            (q, res[k]), rounds[k] = single_ik_call(robot, target), 1
        else:
            q, res[k], rounds[k] = robot.solve_ik(target, iterations=iterations, tolerance=tolerance, q_start=q)
        ee[k] = robot.ee_pose()[:3, 3]
        joints[k] = q
    return Imitation(control, ee, targets, res, rounds, clamped, joints)


# -- the place task of the effect metric (Sec. 7.4.1, 7.4.3) ------------------------------------
def _top_grasp(position) -> np.ndarray:
    """A grasp pose above an object: tool z pointing down (x of the tool along world x)."""
    T = np.eye(4)
    T[:3, :3] = np.diag([1.0, -1.0, -1.0])
    T[:3, 3] = position
    return T


def place_task(spec, camera_pose: np.ndarray, *, seed: int = 0, n_surrounding: int = 3, iterations: int = 100,
               tolerance: float = 1e-4, symmetric: bool = False) -> dict:
    """Replicate a demonstrated end state: move one object to its goal pose on a table.

    Synthetic scene (the real object poses of the place sequences are not available here): a
    table in front of the camera, one active object and ``n_surrounding`` others at seeded random
    poses on it, and a seeded goal pose (position and yaw) for the active object. As in the
    thesis, the object is attached to the end effector (fixed grasp transform), IK drives the
    end effector to the goal, and the final object pose is evaluated with the APE against the
    goal and the RPE against the surrounding objects (:mod:`thesis_lib.metrics.trajectory`).
    """
    from scipy.spatial.transform import Rotation

    from ..metrics.trajectory import effect_ape, effect_rpe

    rng = np.random.default_rng(seed)
    u = np.array([camera_pose[0, 2], camera_pose[1, 2], 0.0])
    u /= np.linalg.norm(u)
    table_xy = camera_pose[:2, 3] + 1.3 * u[:2]
    half = np.array([0.03, 0.03, 0.05])
    top = TABLE_HEIGHT + half[2]

    def on_table(offset_xy, yaw):
        T = np.eye(4)
        T[:3, :3] = Rotation.from_euler("z", yaw).as_matrix()
        T[:3, 3] = [table_xy[0] + offset_xy[0], table_xy[1] + offset_xy[1], top]
        return T

    start = on_table(rng.uniform(-0.25, 0.25, 2), rng.uniform(-np.pi, np.pi))
    goal = on_table(rng.uniform(-0.25, 0.25, 2), rng.uniform(-np.pi, np.pi))
    others = np.stack([on_table(rng.uniform(-0.35, 0.35, 2), rng.uniform(-np.pi, np.pi)) for _ in range(n_surrounding)])
    with direct_client() as client:
        bed = build_testbed(client, camera_pose, table_xy, float(np.arctan2(u[1], u[0])))
        obj = add_box(client, start, half, (0.9, 0.5, 0.1, 1))
        for k, T in enumerate(others):
            bed.objects[f"surrounding_{k}"] = add_box(client, T, half, (0.2, 0.4, 0.8, 1))
        robot = Robot(client, spec)
        approach = np.array([start[:3, 3], goal[:3, 3], start[:3, 3] + [0, 0, 0.15], goal[:3, 3] + [0, 0, 0.15]])
        placement = place_robot(robot, camera_pose, approach)
        # grasp: the end effector above the object's top face, pointing down
        grasp_target = _top_grasp(start[:3, 3] + [0, 0, half[2]])
        quat = Rotation.from_matrix(grasp_target[:3, :3]).as_quat()
        q, grasp_res, _ = robot.solve_ik(grasp_target[:3, 3], quat, iterations, tolerance)
        T_grasp = np.linalg.inv(robot.ee_pose()) @ body_pose(client, obj)  # object in the tool frame
        ee_goal = goal @ np.linalg.inv(T_grasp)
        quat_goal = Rotation.from_matrix(ee_goal[:3, :3]).as_quat()
        q, place_res, rounds = robot.solve_ik(ee_goal[:3, 3], quat_goal, iterations, tolerance, q_start=q)
        final = robot.ee_pose() @ T_grasp
        set_pose(client, obj, final)
        final_read = body_pose(client, obj)
    a = effect_ape(final_read, goal, symmetric)
    r = effect_rpe(final_read, others, goal, others, symmetric)
    return {"robot": spec.name, "seed": seed, "symmetric": symmetric,
            "ape_translation_m": float(a.translation[0]), "ape_rotation_rad": float(a.rotation[0]),
            "rpe_translation_mean_m": r.mean[0], "rpe_rotation_mean_rad": r.mean[1],
            "rpe_sum_squared_translation": r.sum_squared[0], "rpe_sum_squared_rotation": r.sum_squared[1],
            "grasp_ik_residual_m": grasp_res, "place_ik_residual_m": place_res, "ik_rounds": int(rounds),
            "standoff_m": placement.standoff}


# -- Table 7.3: one basic-motion sequence, one robot, KP and GT input --------------------------
INPUTS = ("KP", "GT")


def imitate_sequence(client: int, spec, sequence, *, inputs=INPUTS, iterations: int = 50, tolerance: float = 1e-4,
                     max_dt: float = 0.02, alignments=("none", "se3"), rho: float = 0.6,
                     ik: str = "converged") -> dict:
    """Imitate one Simitate sequence with one robot from the keypoint estimate (KP) and from the
    ground-truth hand (GT); evaluate the end effector against the ground-truth hand.

    ``ik``: ``"converged"`` (ours) or ``"single_call"`` (the published script's one IK call per
    frame, see the module docstring); recorded in the result as ``"ik"``.

    The robot is placed once from the camera pose and the KP estimate (rules 1-3) and the same
    placement serves both inputs. Returns ``{"placement": ..., "KP"/"GT": {"imitation",
    "ape": {alignment: stats}, "residual": stats}}``; APE is the translation error (m) after
    time association (``max_dt``) and the stated alignment.
    """
    from ..metrics.trajectory import Trajectory, evaluate, statistics

    robot = Robot(client, spec)
    placement = place_robot(robot, sequence.camera_pose, sequence.estimate.data, rho)
    hand = sequence.hand
    gt = Trajectory.from_positions(hand.extra["stamps"], hand.data[:, :3], name="hand")
    out = {"robot": spec.name, "sequence": sequence.name, "placement": placement, "ik": ik}
    sources = {"KP": sequence.estimate, "GT": hand}
    for name in inputs:
        src = sources[name]
        failures = robot.ik_failures
        im = imitate(robot, src.extra["stamps"], src.data[:, :3], placement, iterations=iterations,
                     tolerance=tolerance, ik=ik)
        ee = Trajectory.from_positions(im.stamps, im.ee_positions, name=f"{spec.name} end effector")
        out[name] = {"imitation": im, "residual": statistics(im.residuals), "ik_failures": robot.ik_failures - failures,
                     "ape": {al: evaluate(gt, ee, alignment=al, max_dt=max_dt, metrics=("ape", "rpe"))
                             for al in alignments}}
    pb.removeBody(robot.body, physicsClientId=client)
    return out
