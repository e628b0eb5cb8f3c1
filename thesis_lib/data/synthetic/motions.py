"""Class-specific motion programs for the SYNTHETIC skeleton generators.

A class is a *program*: a deterministic sum of joint-angle terms (oscillations, raise-hold-lower
bumps, smooth steps, ramps) over a fixed set of anatomical degrees of freedom (:data:`DOFS`),
drawn once per class from ``np.random.default_rng([class_seed, label])``. The family of a class
(one arm waving, reaching, circling, swinging, both arms, torso, walking, squatting/sitting,
kicking, two-person interaction) fixes which limbs move; the class generator then draws side,
frequencies, phases, amplitudes and postures, plus one or two small idiosyncratic terms, so
classes of one family differ in parameters only and are separable but not trivially.

A sample realises the program with per-subject style (amplitude, speed, handedness) and
per-sample jitter (:meth:`Program.jitter`). Time is normalised, ``u = t / duration`` in
``[0, 1]``, so one program renders at any frame rate (skeleton 30 Hz, IMU 50 Hz, ...).
DoF values are anatomical (flexion, abduction outward, ...); :data:`DOF_SIGN` maps them to
rotation angles about the body axes, so mirroring a program (left-handed subject) is a swap of
left and right DoFs plus a sign flip of the lateral ones (twist, side bend, yaw, sideways step).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from .kinematics import driven_order

#: Rotational DoFs: (driven joint, body axis 0=x 1=y 2=z, anatomical name).
_ROT = (
    ("spine_mid", 0, "flex"), ("spine_mid", 1, "twist"), ("spine_mid", 2, "side"),
    ("neck", 0, "flex"), ("neck", 1, "turn"),
    ("shoulder_right", 0, "flex"), ("shoulder_right", 1, "rot"), ("shoulder_right", 2, "abd"),
    ("elbow_right", 0, "flex"), ("wrist_right", 0, "flex"),
    ("shoulder_left", 0, "flex"), ("shoulder_left", 1, "rot"), ("shoulder_left", 2, "abd"),
    ("elbow_left", 0, "flex"), ("wrist_left", 0, "flex"),
    ("hip_right", 0, "flex"), ("hip_right", 2, "abd"), ("knee_right", 0, "flex"),
    ("hip_left", 0, "flex"), ("hip_left", 2, "abd"), ("knee_left", 0, "flex"),
)
#: Root DoFs: heading (rad, about +y), forward and rightward displacement (m) in the start heading.
_ROOT = ("root.yaw", "root.fwd", "root.lat")

DOFS = tuple(f"{j}.{n}" for j, _, n in _ROT) + _ROOT
N_ROT = len(_ROT)
_INDEX = {name: k for k, name in enumerate(DOFS)}
#: Anatomical value -> rotation angle about the body axis (forward bend is -x, knee flexion is -x,
#: left abduction/rotation point to -x).
DOF_SIGN = np.array([-1, 1, 1, -1, 1, 1, 1, 1, 1, 1, 1, -1, -1, 1, 1, 1, 1, -1, 1, -1, -1], dtype=float)
_LATERAL = {"spine_mid.twist", "spine_mid.side", "neck.turn", "root.yaw", "root.lat"}


def _mirror_maps() -> tuple[np.ndarray, np.ndarray]:
    def swap(name: str) -> str:
        if "_right" in name:
            return name.replace("_right", "_left")
        return name.replace("_left", "_right")

    perm = np.array([_INDEX[swap(n)] for n in DOFS])
    sign = np.array([-1.0 if n in _LATERAL else 1.0 for n in DOFS])
    return perm, sign


MIRROR_PERM, MIRROR_SIGN = _mirror_maps()

#: (driven joint slot in kinematics.driven_order, axis) of each rotational DoF.
_DRIVEN = driven_order()
ROT_TARGET = np.array([[_DRIVEN.index(j), a] for j, a, _ in _ROT])

# term kinds
OSC, BUMP, STEP, RAMP, CONST = range(5)
_ENVELOPED = np.array([True, True, False, False, False])
ENVELOPE = 0.2  # fraction of the action spent ramping in and out of the rest pose


def dof(name: str) -> int:
    return _INDEX[name]


@dataclass(frozen=True)
class Program:
    """A sum of K terms, each on one DoF: arrays of shape (K,).

    OSC   ``env(u) * (offset + amp * sin(2 pi freq u + phase))``
    BUMP  ``env(u) * (offset + amp * b(u))``, ``b`` = ``freq`` raise-hold-lower humps,
          ``s^width`` with ``s = sin^2(pi freq u + phase / 2)`` (``width >= 1``: sharp, a punch) or
          ``1 - (1 - s)^(1 / width)`` (``width < 1``: a held plateau)
    STEP  ``offset + amp * smoothstep((u - centre) / width + 1/2)``
    RAMP  ``offset + amp * u``;  CONST ``offset``
    with ``env`` a quintic ramp from and back to the rest pose over the first and last
    :data:`ENVELOPE` of the action; its first and second derivatives vanish at the ends, so a
    sample starts and ends at rest (an IMU there reads gravity only).
    """

    dof: np.ndarray
    kind: np.ndarray
    offset: np.ndarray
    amp: np.ndarray
    freq: np.ndarray
    phase: np.ndarray
    centre: np.ndarray
    width: np.ndarray

    @staticmethod
    def from_terms(terms: list[tuple]) -> "Program":
        """``terms``: tuples ``(dof_name, kind, offset, amp, freq=1, phase=0, centre=.5, width=1)``."""
        cols = list(zip(*[(dof(t[0]), t[1], *t[2:], *(1.0, 0.0, 0.5, 1.0)[len(t) - 4:]) for t in terms]))
        arrays = [np.asarray(c, dtype=int if k < 2 else float) for k, c in enumerate(cols)]
        return Program(*arrays)

    def __len__(self) -> int:
        return len(self.dof)

    def __add__(self, other: "Program") -> "Program":
        return Program(*(np.concatenate([getattr(self, f), getattr(other, f)]) for f in _FIELDS))

    def mirrored(self) -> "Program":
        """The same motion performed with the other side of the body."""
        perm_of = MIRROR_PERM[self.dof]
        s = MIRROR_SIGN[self.dof]
        return replace(self, dof=perm_of, offset=self.offset * s, amp=self.amp * s)

    def jitter(self, rng: np.random.Generator, amp_scale: float = 1.0, amp_sd: float = 0.1,
               phase_sd: float = 0.25, offset_sd: float = 0.05, freq_sd: float = 0.04) -> "Program":
        """A realisation: amplitudes scaled (subject style) and every parameter perturbed a little."""
        k = len(self)
        osc = self.kind == OSC
        return replace(
            self,
            amp=self.amp * amp_scale * (1.0 + amp_sd * rng.standard_normal(k)),
            offset=self.offset * (1.0 + amp_sd * rng.standard_normal(k)) + offset_sd * rng.standard_normal(k)
            * (self.kind != RAMP),
            freq=np.where(osc, self.freq * (1.0 + freq_sd * rng.standard_normal(k)), self.freq),
            phase=self.phase + phase_sd * rng.standard_normal(k) * osc,
            centre=self.centre + 0.03 * rng.standard_normal(k),
        )

    def evaluate(self, u: np.ndarray) -> np.ndarray:
        """DoF values at normalised times ``u`` (T,) -> (T, len(DOFS))."""
        u = u[:, None]
        env = _smoothstep(u / ENVELOPE) * _smoothstep((1.0 - u) / ENVELOPE)
        arg = 2 * np.pi * self.freq * u + self.phase
        # ``freq`` smooth humps over [0, 1]: narrow peaks for width > 1, flat plateaus for width < 1
        s2 = np.sin(0.5 * arg) ** 2
        bump = np.where(self.width >= 1.0, s2 ** self.width, 1.0 - (1.0 - s2) ** (1.0 / self.width))
        curves = np.select(
            [self.kind == OSC, self.kind == BUMP, self.kind == STEP, self.kind == RAMP],
            [env * (self.offset + self.amp * np.sin(arg)),
             env * (self.offset + self.amp * bump),
             self.offset + self.amp * _smoothstep((u - self.centre) / self.width + 0.5),
             self.offset + self.amp * u],
            default=np.broadcast_to(self.offset, (len(u), len(self))))
        return curves @ self._onehot()

    def _onehot(self) -> np.ndarray:
        m = np.zeros((len(self), len(DOFS)))
        m[np.arange(len(self)), self.dof] = 1.0
        return m


_FIELDS = ("dof", "kind", "offset", "amp", "freq", "phase", "centre", "width")


def _smoothstep(x: np.ndarray) -> np.ndarray:
    """Quintic smoothstep: 0 -> 1 on [0, 1] with zero first and second derivatives at both ends."""
    x = np.clip(x, 0.0, 1.0)
    return x * x * x * (x * (6.0 * x - 15.0) + 10.0)


def local_rotation_angles(values: np.ndarray) -> np.ndarray:
    """DoF values (T, len(DOFS)) -> Euler angles (T, n_driven, 3) for :func:`kinematics.rotation_yxz`."""
    angles = np.zeros((values.shape[0], len(_DRIVEN), 3))
    angles[:, ROT_TARGET[:, 0], ROT_TARGET[:, 1]] = values[:, :N_ROT] * DOF_SIGN
    return angles


# ----------------------------------------------------------------------------------------------
# Families: each draws one class's terms (right-handed) and a readable verb from the class rng.

def _arm_wave(r: np.random.Generator) -> tuple[str, list]:
    f = r.uniform(2.0, 5.0)
    moving = r.choice(["elbow_right.flex", "shoulder_right.abd", "shoulder_right.rot"])
    terms = [("shoulder_right.abd", OSC, r.uniform(1.3, 2.6), 0.0), ("shoulder_right.flex", OSC, r.uniform(0.0, 0.9), 0.0),
             ("elbow_right.flex", OSC, r.uniform(0.3, 1.3), 0.0), (moving, OSC, 0.0, r.uniform(0.3, 0.6), f, r.uniform(0, 6.3))]
    return ("wave" if moving == "elbow_right.flex" else "shake" if moving == "shoulder_right.rot" else "flap"), terms


def _arm_reach(r: np.random.Generator) -> tuple[str, list]:
    n = int(r.integers(1, 4))
    height = r.uniform(0.8, 1.8)
    sharp = r.choice([0.5, 1.0, 2.0])
    terms = [("shoulder_right.flex", BUMP, 0.0, height, n, 0.0, 0.5, sharp),
             ("shoulder_right.abd", BUMP, 0.0, r.uniform(-0.3, 0.5), n, 0.0, 0.5, sharp),
             ("elbow_right.flex", OSC, r.uniform(0.8, 1.6), 0.0), ("elbow_right.flex", BUMP, 0.0, -r.uniform(0.6, 1.2), n, 0.0, 0.5, sharp),
             ("spine_mid.flex", BUMP, 0.0, r.uniform(0.0, 0.35), n, 0.0, 0.5, sharp)]
    verb = "punch" if sharp > 1 else "point" if height > 1.4 else "push" if n > 1 else "reach"
    return verb, terms


def _arm_circle(r: np.random.Generator) -> tuple[str, list]:
    f = r.uniform(1.0, 3.0)
    direction = r.choice([-1.0, 1.0])
    a = r.uniform(0.3, 0.6)
    terms = [("shoulder_right.flex", OSC, r.uniform(0.8, 1.5), a, f, 0.0),
             ("shoulder_right.abd", OSC, r.uniform(0.1, 0.6), a, f, direction * np.pi / 2),
             ("elbow_right.flex", OSC, r.uniform(0.1, 0.6), 0.0)]
    return ("circle clockwise" if direction > 0 else "circle anticlockwise"), terms


def _arm_swing(r: np.random.Generator) -> tuple[str, list]:
    f = r.uniform(0.5, 1.5)
    phase = r.uniform(0, 6.3)
    terms = [("shoulder_right.flex", OSC, r.uniform(0.3, 1.2), r.uniform(0.9, 1.5), f, phase),
             ("spine_mid.twist", OSC, 0.0, r.uniform(0.15, 0.45), f, phase),
             ("elbow_right.flex", OSC, r.uniform(0.2, 0.9), r.uniform(0.0, 0.5), f, phase + 1.0)]
    return ("throw" if f < 1.0 else "swing"), terms


def _both_arms(r: np.random.Generator) -> tuple[str, list]:
    style = r.choice(["clap", "cross", "curl", "raise"])
    f = r.uniform(1.5, 4.0) if style != "raise" else 1.0
    terms = []
    for side in ("right", "left"):
        if style == "clap":
            terms += [(f"shoulder_{side}.flex", OSC, r.uniform(1.0, 1.5), 0.0), (f"elbow_{side}.flex", OSC, r.uniform(0.2, 0.7), 0.0),
                      (f"shoulder_{side}.abd", OSC, 0.35, 0.35, f, 0.0)]
        elif style == "cross":
            terms += [(f"shoulder_{side}.flex", OSC, r.uniform(1.2, 1.6), 0.0), (f"shoulder_{side}.abd", OSC, -0.6, 0.25, f, 0.0),
                      (f"elbow_{side}.flex", OSC, r.uniform(0.6, 1.4), 0.0)]
        elif style == "curl":
            terms += [(f"elbow_{side}.flex", OSC, 1.2, r.uniform(0.7, 1.1), f, 0.0 if side == "right" else r.choice([0.0, np.pi])),
                      (f"shoulder_{side}.flex", OSC, r.uniform(0.0, 0.5), 0.0)]
        else:
            terms += [(f"shoulder_{side}.abd", BUMP, 0.0, r.uniform(1.2, 2.5), f, 0.0, 0.5, 0.7),
                      (f"shoulder_{side}.flex", BUMP, 0.0, r.uniform(0.0, 0.8), f, 0.0, 0.5, 0.7)]
    return f"{style} both arms", terms


def _torso(r: np.random.Generator) -> tuple[str, list]:
    style = r.choice(["bow", "twist", "nod", "side bend"])
    n = int(r.integers(1, 3))
    if style == "bow":
        terms = [("spine_mid.flex", BUMP, 0.0, r.uniform(0.5, 1.0), n, 0.0, 0.5, 0.7), ("neck.flex", BUMP, 0.0, r.uniform(0.1, 0.4), n)]
    elif style == "twist":
        terms = [("spine_mid.twist", OSC, 0.0, r.uniform(0.4, 0.8), r.uniform(1.0, 3.0), 0.0),
                 ("shoulder_right.abd", OSC, r.uniform(0.2, 0.7), 0.0), ("shoulder_left.abd", OSC, r.uniform(0.2, 0.7), 0.0)]
    elif style == "nod":
        terms = [("neck.flex", OSC, 0.1, r.uniform(0.3, 0.5), r.uniform(2.0, 4.0), 0.0), ("neck.turn", OSC, 0.0, r.uniform(0.0, 0.4), 1.0, 0.0)]
    else:
        terms = [("spine_mid.side", OSC, 0.0, r.uniform(0.3, 0.6), r.uniform(1.0, 2.0), 0.0),
                 ("shoulder_right.abd", OSC, r.uniform(0.0, 2.5), 0.0)]
    return style, terms


def _walk(r: np.random.Generator, jog: bool | None = None) -> tuple[str, list]:
    jog = bool(r.random() < 0.35) if jog is None else jog
    cycles = r.uniform(2.5, 4.0) if jog else r.uniform(1.5, 3.0)
    hip = r.uniform(0.45, 0.65) if jog else r.uniform(0.3, 0.45)
    heading = r.choice([0.0, np.pi / 2, np.pi, -np.pi / 2, np.pi / 4])
    distance = r.uniform(1.2, 2.2) if jog else r.uniform(0.8, 1.6)  # metres: stays inside a Kinect's view
    terms = [("root.yaw", CONST, heading, 0.0), ("root.fwd", RAMP, -distance / 2, distance)]
    for side, ph in (("right", 0.0), ("left", np.pi)):
        other = "left" if side == "right" else "right"
        terms += [(f"hip_{side}.flex", OSC, 0.1, hip, cycles, ph),
                  (f"knee_{side}.flex", OSC, 0.5 * hip + 0.2, 0.5 * hip + 0.2, cycles, ph + np.pi / 2),
                  (f"shoulder_{other}.flex", OSC, 0.0, 0.6 * hip, cycles, ph),
                  (f"elbow_{other}.flex", OSC, 1.4 if jog else 0.3, 0.0)]
    turn = {0.0: "forward", np.pi: "back", np.pi / 4: "diagonally"}.get(float(heading), "sideways")
    return f"{'jog' if jog else 'walk'} {turn}", terms


def _squat_sit(r: np.random.Generator) -> tuple[str, list]:
    style = r.choice(["squat", "sit down", "stand up", "lunge"])
    if style in ("squat", "lunge"):
        n = int(r.integers(1, 4))
        depth = r.uniform(0.8, 1.4)
        if style == "squat":
            terms = [(f"hip_{s}.flex", BUMP, 0.0, depth, n) for s in ("right", "left")]
            terms += [(f"knee_{s}.flex", BUMP, 0.0, 1.6 * depth, n) for s in ("right", "left")]
            terms += [("spine_mid.flex", BUMP, 0.0, 0.3 * depth, n), ("shoulder_right.flex", BUMP, 0.0, r.uniform(0, 1.5), n),
                      ("shoulder_left.flex", BUMP, 0.0, r.uniform(0, 1.5), n)]
        else:
            terms = [("hip_right.flex", BUMP, 0.0, depth, n), ("knee_right.flex", BUMP, 0.0, depth, n),
                     ("hip_left.flex", BUMP, 0.0, -0.4 * depth, n), ("knee_left.flex", BUMP, 0.0, 1.3 * depth, n),
                     ("root.fwd", BUMP, 0.0, 0.4 * depth, n)]
        return style, terms
    sign = 1.0 if style == "sit down" else -1.0
    start = 0.0 if sign > 0 else 1.0
    w = r.uniform(0.3, 0.6)
    terms = [(f"hip_{s}.flex", STEP, 1.5 * start, 1.5 * sign, 1.0, 0.0, 0.5, w) for s in ("right", "left")]
    terms += [(f"knee_{s}.flex", STEP, 1.5 * start, 1.5 * sign, 1.0, 0.0, 0.5, w) for s in ("right", "left")]
    terms += [("spine_mid.flex", BUMP, 0.0, r.uniform(0.2, 0.6), 1.0)]
    return style, terms


def _kick(r: np.random.Generator) -> tuple[str, list]:
    n = int(r.integers(1, 3))
    sharp = r.choice([0.5, 2.0])
    terms = [("hip_right.flex", BUMP, 0.0, r.uniform(0.7, 1.4), n, 0.0, 0.5, sharp),
             ("knee_right.flex", BUMP, 0.0, r.uniform(0.2, 1.2), n, 0.0, 0.5, 2 * sharp),
             ("hip_right.abd", BUMP, 0.0, r.uniform(-0.1, 0.5), n, 0.0, 0.5, sharp),
             ("shoulder_left.flex", BUMP, 0.0, r.uniform(0.0, 0.6), n)]
    return ("kick" if sharp > 1 else "raise leg"), terms


def _idle(r: np.random.Generator) -> tuple[str, list]:
    return "stand still", [("spine_mid.flex", OSC, 0.0, r.uniform(0.01, 0.03), r.uniform(0.5, 1.5), 0.0)]


FAMILIES = {"arm_wave": _arm_wave, "arm_reach": _arm_reach, "arm_circle": _arm_circle, "arm_swing": _arm_swing,
            "both_arms": _both_arms, "torso": _torso, "walk": _walk, "squat_sit": _squat_sit, "kick": _kick,
            "idle": _idle, "walking": lambda r: _walk(r, jog=False), "running": lambda r: _walk(r, jog=True)}
#: Families that move one side of the body (drawn left, right or both).
SIDED = {"arm_wave", "arm_reach", "arm_circle", "arm_swing", "kick"}
#: The family of class ``label`` when a spec names none: a fixed cycle, so families stay balanced.
DEFAULT_CYCLE = ("arm_wave", "arm_reach", "both_arms", "arm_circle", "torso", "arm_swing", "walk", "arm_reach",
                 "squat_sit", "kick")
ARM_FAMILIES = ("arm_wave", "arm_reach", "arm_circle", "arm_swing", "both_arms")
LEG_FAMILIES = ("walk", "walking", "running", "squat_sit", "kick")
#: The action length the families' cycle counts are written for (100 frames at 30 Hz); longer
#: actions repeat their pattern (a 10 s walk takes more steps than a 3 s one).
NOMINAL_SECONDS = 100 / 30
INTERACTION_RESPONSES = ("mirror", "step back", "lean back", "stand still")


@dataclass(frozen=True)
class ClassMotion:
    """One class: a program per person (one or two), a readable name, its duration factor."""

    label: int
    name: str
    family: str
    programs: tuple[Program, ...]
    duration: float  # multiplies the spec's mean duration
    sensor_site: str  # where a body-worn IMU sits for this class ("wrist_right", "thigh_right", ...)


def _idiosyncratic(r: np.random.Generator, k: int) -> list:
    """Small extra terms on random DoFs: each class moves in its own slightly peculiar way."""
    names = [n for n in DOFS[:N_ROT]]
    return [(names[int(r.integers(len(names)))], OSC, r.uniform(-0.15, 0.15), r.uniform(0.05, 0.2), r.uniform(0.5, 3.0),
             r.uniform(0, 6.3)) for _ in range(k)]


def _repeat(program: Program, seconds: float) -> Program:
    n = max(1, int(round(seconds / NOMINAL_SECONDS)))
    if n == 1:
        return program
    periodic = (program.kind == OSC) | (program.kind == BUMP)
    return replace(program, freq=np.where(periodic, program.freq * n, program.freq),
                   amp=np.where(program.kind == RAMP, program.amp * n, program.amp))


def make_class(label: int, class_seed: int = 0, family: str | None = None, two_person: bool = False,
               side: str | None = None, seconds: float = NOMINAL_SECONDS) -> ClassMotion:
    """The motion of class ``label``: depends only on its arguments, never on a sample seed.

    ``side`` forces one-sided families to ``"right"``/``"left"`` (e.g. UTD-MHAD's right-handed
    actions); ``seconds`` is the nominal action length (longer actions repeat their pattern).
    """
    r = np.random.default_rng([class_seed, 7, label])
    if two_person:
        m = _make_interaction(label, r)
        return replace(m, programs=tuple(_repeat(p, seconds) for p in m.programs))
    family = family or DEFAULT_CYCLE[label % len(DEFAULT_CYCLE)]
    if family not in FAMILIES:
        raise ValueError(f"unknown motion family {family!r}; known: {sorted(FAMILIES)}")
    verb, terms = FAMILIES[family](r)
    program = Program.from_terms(terms + _idiosyncratic(r, int(r.integers(1, 3))) if family != "idle" else terms)
    program = _repeat(program, seconds)
    drawn_side = ""
    if family in SIDED:
        drawn_side = str(r.choice(["right", "left", "both"], p=[0.6, 0.25, 0.15] if family != "kick" else [0.7, 0.3, 0.0]))
    if side is not None and family in SIDED:
        drawn_side = side
    side = drawn_side
    if side:
        if side == "left":
            program = program.mirrored()
        elif side == "both":  # both sides at once; lateral terms (twist) cancel
            program = program + program.mirrored()
    tempo = r.choice(["slowly", "", "quickly"]) if family != "idle" else ""
    duration = {"slowly": 1.3, "": 1.0, "quickly": 0.75}[tempo] * r.uniform(0.85, 1.15)
    name = " ".join(w for w in ("synthetic", verb, side, tempo) if w)
    site = "thigh_right" if family in LEG_FAMILIES else ("wrist_left" if side == "left" else "wrist_right")
    return ClassMotion(label, name, family, (program,), duration, site)


def _make_interaction(label: int, r: np.random.Generator) -> ClassMotion:
    family = r.choice(["arm_reach", "both_arms", "arm_swing", "kick", "arm_wave"])
    verb, terms = FAMILIES[family](r)
    actor = Program.from_terms(terms + _idiosyncratic(r, 1))
    response = r.choice(INTERACTION_RESPONSES)
    if response == "mirror":
        partner = actor.jitter(r, amp_sd=0.05, phase_sd=0.1)
    elif response == "step back":
        partner = Program.from_terms([("root.fwd", BUMP, 0.0, -r.uniform(0.2, 0.5), 1.0), ("spine_mid.flex", BUMP, 0.0, -0.2, 1.0),
                                      ("shoulder_right.flex", BUMP, 0.0, r.uniform(0.2, 0.8), 1.0)])
    elif response == "lean back":
        partner = Program.from_terms([("spine_mid.flex", BUMP, 0.0, -r.uniform(0.2, 0.4), 1.0),
                                      ("shoulder_left.abd", BUMP, 0.0, r.uniform(0.3, 1.0), 1.0),
                                      ("shoulder_right.abd", BUMP, 0.0, r.uniform(0.3, 1.0), 1.0)])
    else:
        partner = Program.from_terms(_idle(r)[1])
    says = {"mirror": "does the same", "step back": "steps back", "lean back": "leans back", "stand still": "stands still"}
    name = f"synthetic {verb} towards partner, partner {says[str(response)]}"
    return ClassMotion(label, name, "interaction", (actor, partner), r.uniform(0.85, 1.2), "wrist_right")


def class_table(n_classes: int, class_seed: int = 0, families: tuple[str, ...] | None = None,
                two_person: frozenset[int] = frozenset(), side: str | None = None,
                seconds: float = NOMINAL_SECONDS, names: tuple[str, ...] | None = None) -> tuple[ClassMotion, ...]:
    """All classes of a spec, with names made unique by a numeric suffix where two coincide
    (``names`` replaces the generated names)."""
    if families is not None and len(families) != n_classes:
        raise ValueError(f"families names {len(families)} classes, expected {n_classes}")
    if names is not None and len(names) != n_classes:
        raise ValueError(f"{len(names)} class names for {n_classes} classes")
    classes, seen = [], {}
    for c in range(n_classes):
        m = make_class(c, class_seed, families[c] if families else None, c in two_person, side, seconds)
        if names is not None:
            m = replace(m, name=names[c])
        seen[m.name] = seen.get(m.name, 0) + 1
        if seen[m.name] > 1:
            m = replace(m, name=f"{m.name} {seen[m.name]}")
        classes.append(m)
    return tuple(classes)
