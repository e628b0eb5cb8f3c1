"""Chapter 7 (Simitate): Table 7.2 (sequence overview) and Table 7.3 (imitation by IK).

**Table 7.2** is a statistic of the dataset (``count`` cells): per class the number of
sequences, their average length (s) and total length (min), from the full
``category/class/person/sequence`` tree where the data root has it, else from the five example
sequences, which support the average length only (one sequence per class).

**Table 7.3** rows are :class:`ImitationSpec`: sequence x robot x input (``KP``: the keypoint
estimate, ``GT``: the ground-truth hand) x IK mechanism. Running a spec imitates the input with
the robot in PyBullet (:func:`thesis_lib.sim.imitation.imitate_sequence`) and evaluates the end
effector against the ground-truth hand in the world frame without alignment: the Min / Max /
Mean / RMSE translation error in m (``result`` cells).

IK mechanisms: ``"single_call"`` is the published baseline (one IK call per frame),
``"converged"`` iterates IK to convergence at every stamp. Rows named as in the thesis
(``"Circle, TIAGo GT"``) use the thesis's mechanism where :mod:`thesis_lib.sim.imitation`
offers it (:func:`thesis_ik`); the other mechanism's rows carry a suffix and are flagged "not
in thesis" by ``compare``. By default KP rows use the thesis's mechanism and GT rows every
available one, so that the effect of the mechanism is measured on clean input.

Robots: the thesis uses TIAGo and Sawyer; without a Sawyer URDF the Franka Panda stands in.
Its rows are named after the Panda (not in the thesis); :func:`thesis_comparison` sets them
beside the thesis's Sawyer rows as a reference only.
"""

from __future__ import annotations

import inspect
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable, Sequence

import numpy as np

from ..data import simitate as S
from .base import Cell, RowSpec

TABLE_OVERVIEW = "7.2"
TABLE_IMITATION = "7.3"
INPUTS = ("KP", "GT")
IK_MECHANISMS = ("single_call", "converged")
#: How a mechanism is named in row suffixes and notes.
IK_LABELS = {"single_call": "one IK call per frame", "converged": "IK to convergence"}
#: The thesis's robots; any other robot is compared with the Sawyer rows, as a reference only.
THESIS_ROBOTS = ("TIAGo", "Sawyer")
STAND_IN_FOR = "Sawyer"
#: Table 7.3 columns and the statistics of :func:`thesis_lib.metrics.trajectory.statistics`.
ERROR_COLUMNS = (("Min", "min"), ("Max", "max"), ("Mean", "mean"), ("RMSE", "rmse"))
#: Table 7.2 columns, the keys of :func:`thesis_lib.data.simitate.sequence_overview`, units.
OVERVIEW_COLUMNS = (("# Seq", "n_sequences", "count"), ("Avg. Length in s", "avg_length_s", "s"),
                    ("Total Length in m", "total_length_min", "min"))


# -- the sequences ---------------------------------------------------------------------------

def motion_label(sequence_name: str) -> str:
    """``"heart_2018-08-23-18-02-06"`` -> ``"Heart"`` (the thesis's name of the basic motion)."""
    motion, _ = S.parse_sequence_name(sequence_name)
    return {v: k for k, v in S.BASIC_MOTIONS.items()}.get(motion, sequence_name)


def load_sequences(root: Path | None, *, motions: Sequence[str] | None = None, require_real: bool = False,
                   seed: int = 0) -> tuple[list[S.SimitateSequence], list, str]:
    """The basic-motion example sequences under ``<root>/examples`` (``root``: the Simitate
    folder of the data root, or None), as ``(sequences, skipped, source)``.

    Without them, two synthetic demonstrations stand in (``source="synthetic"``), unless
    ``require_real``, which raises :class:`FileNotFoundError` naming the missing folder.
    ``motions`` keeps only those file-name prefixes (``"circle"``, ``"heart"``, ...).
    """
    folder = Path(root) / "examples" if root is not None else None
    if folder is not None and folder.is_dir():
        loaded = S.load_examples(folder, on_error="skip")
        seqs, skipped = loaded.samples, loaded.skipped
        source = "real"
    elif require_real:
        missing = folder if folder is not None else "simitate/examples under the data root (none found)"
        raise FileNotFoundError(f"require_real: the Simitate example sequences are missing: {missing}")
    else:
        from ..data import synthetic

        seqs, skipped, source = [synthetic.simitate_sequence(m, seed=seed) for m in ("circle", "heart")], [], "synthetic"
    if motions is not None:
        seqs = [s for s in seqs if s.motion in motions]
    return seqs, skipped, source


def sequence_table(sequences: Iterable[S.SimitateSequence]) -> tuple[list[str], list[list]]:
    """The sequences as read: hand poses, rate, duration, keypoint estimates, frame pairs, path."""
    from ..metrics.trajectory import Trajectory

    header = ["sequence", "hand poses", "rate Hz", "duration s", "KP estimates", "frame pairs", "hand path m"]
    rows = []
    for s in sequences:
        stamps = s.hand.extra["stamps"]
        path = Trajectory.from_positions(stamps, s.hand.data[:, :3]).path_length
        rows.append([s.name, int(s.hand.n_frames), round(float(s.hand.rate_hz), 2), float(stamps[-1] - stamps[0]),
                     int(s.estimate.n_frames) if s.estimate is not None else 0, len(s.tf), float(path)])
    return header, rows


def keypoint_error_table(sequences: Iterable[S.SimitateSequence], max_dt: float,
                         alignments: Sequence[str] = ("none", "se3", "sim3")) -> tuple[list[str], list[list]]:
    """APE (and RMSE of the RPE) of the raw keypoint estimate against the ground-truth hand, m."""
    from ..metrics.trajectory import Trajectory, evaluate

    header = ["sequence", "alignment", "pairs", "min", "max", "mean", "median", "RMSE", "RMSE(RPE)"]
    rows = []
    for s in sequences:
        if s.estimate is None:
            continue
        gt = Trajectory.from_positions(s.hand.extra["stamps"], s.hand.data[:, :3])
        est = Trajectory.from_positions(s.estimate.extra["stamps"], s.estimate.data)
        for al in alignments:
            r = evaluate(gt, est, alignment=al, max_dt=max_dt)
            st = r["ape"]["translation"]
            rows.append([s.name, al, int(r["settings"]["n_associated"])]
                        + [float(st[k]) for k in ("min", "max", "mean", "median", "rmse")]
                        + [float(r["rpe"]["translation"]["rmse"])])
    return header, rows


# -- Table 7.2 -------------------------------------------------------------------------------

def example_records(folder: str | Path) -> list[S.SequenceRecord]:
    """One :class:`~thesis_lib.data.simitate.SequenceRecord` per example sequence
    (``<folder>/*.csv``), in the category "Basic Motions", classed by its file-name prefix."""
    records = []
    for csv_path in sorted(Path(folder).glob("*.csv")):
        records.append(S.SequenceRecord("Basic Motions", motion_label(csv_path.stem), "example", csv_path.stem,
                                        csv_path, S.csv_duration(csv_path)))
    return records


def sequence_records(root: str | Path) -> tuple[list[S.SequenceRecord], list, bool]:
    """``(records, skipped, full)``: the full dataset tree where ``root`` has it (``full``),
    else the example sequences."""
    records, skipped = S.scan_dataset(root, on_error="skip")
    if records:
        return records, skipped, True
    return example_records(Path(root) / "examples"), skipped, False


def overview_cells(records: Iterable[S.SequenceRecord], full: bool, row_names: Iterable[str],
                   source: str = "real") -> list[Cell]:
    """Table 7.2 ``count`` cells for the classes among ``row_names`` (matched case-insensitively:
    the thesis writes "Zickzack" there). With the examples only (``full=False``) every class has
    one sequence, so only the average length is a cell; the note says how many sequences."""
    rows = {name.lower(): name for name in row_names}
    columns = OVERVIEW_COLUMNS if full else tuple(c for c in OVERVIEW_COLUMNS if c[1] == "avg_length_s")
    cells = []
    for o in S.sequence_overview(records):
        row = rows.get(o["class"].lower())
        if row is None:
            continue
        note = f"{o['n_sequences']} sequence(s)" + ("" if full else ", examples only")
        cells += [Cell(TABLE_OVERVIEW, row, column, o[key], "count", unit, source, note=note)
                  for column, key, unit in columns]
    return cells


# -- Table 7.3: the rows ---------------------------------------------------------------------

def available_ik_mechanisms() -> tuple[str, ...]:
    """The IK mechanisms :func:`thesis_lib.sim.imitation.imitate_sequence` offers: both where it
    takes ``ik=``, else only its built-in iteration to convergence."""
    from ..sim.imitation import imitate_sequence

    return IK_MECHANISMS if "ik" in inspect.signature(imitate_sequence).parameters else ("converged",)


def thesis_ik(inp: str = "GT") -> str:
    """The mechanism whose rows carry the thesis's row names for input ``inp``.

    GT: the published one-call-per-frame baseline where it is available (the mechanism that
    produced the thesis's 0.024-0.036 m), else the only one there is. KP: IK to convergence,
    as these rows were regenerated before the published mechanism was added: their error is
    the keypoint estimate's, which the IK then follows as closely as it can.
    """
    if inp == "KP":
        return "converged"
    return "single_call" if "single_call" in available_ik_mechanisms() else "converged"


def row_name(motion: str, robot: str, inp: str, ik: str, primary_ik: str | None = None) -> str:
    """``"Circle, TIAGo GT"`` for the input's thesis-named mechanism, e.g.
    ``"Circle, TIAGo GT (IK to convergence)"`` for the other."""
    primary_ik = primary_ik or thesis_ik(inp)
    base = f"{motion}, {robot} {inp}"
    return base if ik == primary_ik else f"{base} ({IK_LABELS[ik]})"


@dataclass(frozen=True)
class ImitationSpec(RowSpec):
    """One row of Table 7.3: which sequence, robot, input and IK mechanism."""

    sequence: str  # sequence name, e.g. "heart_2018-08-23-18-02-06"
    robot: str  # RobotSpec.name: "TIAGo", "Panda", "Sawyer", ...
    input: str  # "KP" or "GT"
    ik: str  # "single_call" or "converged"

    def __post_init__(self):
        if self.input not in INPUTS:
            raise ValueError(f"input must be one of {INPUTS}, not {self.input!r}")
        if self.ik not in IK_MECHANISMS:
            raise ValueError(f"ik must be one of {IK_MECHANISMS}, not {self.ik!r}")

    @property
    def thesis_row(self) -> str:
        """The thesis row this one is compared with (the Sawyer's for a stand-in robot)."""
        robot = self.robot if self.robot in THESIS_ROBOTS else STAND_IN_FOR
        return f"{motion_label(self.sequence)}, {robot} {self.input}"


def row_specs(sequence_names: Iterable[str], robot_names: Iterable[str], *,
              variants: dict[str, Sequence[str]] | None = None) -> list[ImitationSpec]:
    """Table 7.3 rows, sequence-major as in the thesis. ``variants`` maps an input to its IK
    mechanisms; default: KP with its thesis-named mechanism, GT with every available one."""
    available = available_ik_mechanisms()
    primary = {inp: thesis_ik(inp) for inp in INPUTS}
    variants = variants or {"KP": (primary["KP"],),
                            "GT": (primary["GT"],) + tuple(m for m in available if m != primary["GT"])}
    for inp, iks in variants.items():
        missing = [m for m in iks if m not in available]
        if missing:
            raise ValueError(f"IK mechanism(s) {missing} for {inp} not offered by sim.imitation (has {available})")
    robots = list(robot_names)
    return [ImitationSpec(TABLE_IMITATION, row_name(motion_label(seq), robot, inp, ik, primary[inp]), seq, robot, inp, ik)
            for seq in sequence_names for robot in robots for inp in INPUTS for ik in variants.get(inp, ())]


# -- Table 7.3: running them -----------------------------------------------------------------

@dataclass(frozen=True)
class ImitationConfig:
    """Settings of the imitation (see :mod:`thesis_lib.sim.imitation`)."""

    iterations: int = 50  # IK rounds per target when iterating to convergence
    tolerance: float = 1e-4  # m
    max_dt: float = 0.02  # s, association of end-effector and ground-truth stamps
    rho: float = 0.6  # placement: preferred shoulder distance as a fraction of the reach


@dataclass
class Outcome:
    """One spec run: the imitation, its evaluation, the placement, and the sequence it ran on."""

    spec: ImitationSpec
    sequence: S.SimitateSequence
    result: dict  # imitate_sequence(...)[input]: imitation, ape per alignment, residual, ik_failures
    placement: object
    extra: dict = field(default_factory=dict)


def execute(specs: Sequence[ImitationSpec], sequences: Sequence[S.SimitateSequence], robots: Sequence,
            config: ImitationConfig = ImitationConfig(), client: int | None = None) -> list[Outcome]:
    """Run every spec; one :func:`imitate_sequence` call per (sequence, robot, mechanism) with the
    inputs asked for, so KP and GT share the placement as in the thesis. ``robots`` are
    :class:`~thesis_lib.sim.robots.RobotSpec` objects, matched by name. Outcomes in spec order."""
    from ..sim.imitation import imitate_sequence
    from ..sim.scene import direct_client

    by_seq = {s.name: s for s in sequences}
    by_robot = {r.name: r for r in robots}
    for spec in specs:
        if spec.sequence not in by_seq:
            raise KeyError(f"{spec.row}: no sequence {spec.sequence!r}; loaded: {sorted(by_seq)}")
        if spec.robot not in by_robot:
            raise KeyError(f"{spec.row}: no robot {spec.robot!r}; given: {sorted(by_robot)}")
    groups: dict[tuple[str, str, str], list[ImitationSpec]] = {}
    for spec in specs:
        groups.setdefault((spec.sequence, spec.robot, spec.ik), []).append(spec)
    ik_keyword = "ik" in inspect.signature(imitate_sequence).parameters
    done: dict[ImitationSpec, Outcome] = {}

    def run_group(c, seq, robot, ik, group):
        kwargs = dict(inputs=tuple(dict.fromkeys(s.input for s in group)), iterations=config.iterations,
                      tolerance=config.tolerance, max_dt=config.max_dt, rho=config.rho)
        if ik_keyword:
            kwargs["ik"] = ik
        res = imitate_sequence(c, by_robot[robot], by_seq[seq], **kwargs)
        for spec in group:
            done[spec] = Outcome(spec, by_seq[seq], res[spec.input], res["placement"])

    from ..progress import steps

    # Progress on the terminal of whoever runs regenerate, not in the notebook.
    for (seq, robot, ik), group in steps(groups.items(), "Table 7.3",
                                         label=lambda kv: f"{motion_label(kv[0][0])}, {kv[0][1]}, {IK_LABELS[kv[0][2]]}"):
        if client is not None:
            run_group(client, seq, robot, ik, group)
            continue
        # A fresh PyBullet server per group, so no group depends on what an earlier one loaded and
        # removed: in one reproducer (Panda imitating "heart" right after a TIAGo in the same
        # server) the Panda's APE RMSE was 0.281 m instead of 0.000 m in a fresh server.
        with direct_client() as c:
            run_group(c, seq, robot, ik, group)
    return [done[s] for s in specs]


def cells(outcomes: Iterable[Outcome], source: str) -> list[Cell]:
    """Table 7.3 ``result`` cells: translation error (m) of the end effector against the
    ground-truth hand, world frame, no alignment."""
    out = []
    for o in outcomes:
        st = o.result["ape"]["none"]["ape"]["translation"]
        note = IK_LABELS[o.spec.ik] + ("" if o.spec.robot in THESIS_ROBOTS else f"; {o.spec.robot} for {STAND_IN_FOR}")
        out += [Cell(TABLE_IMITATION, o.spec.row, column, st[key], "result", "m", source, note=note)
                for column, key in ERROR_COLUMNS]
    return out


def run(specs: Sequence[ImitationSpec], sequences: Sequence[S.SimitateSequence], robots: Sequence, source: str,
        config: ImitationConfig = ImitationConfig()) -> list[Cell]:
    """Specs -> Table 7.3 cells (:func:`execute`, then :func:`cells`)."""
    return cells(execute(specs, sequences, robots, config), source)


# -- Table 7.3: the tables beside it ---------------------------------------------------------

def _stats(o: Outcome, alignment: str) -> dict:
    return o.result["ape"][alignment]["ape"]["translation"]


# The tables hold plain floats at full precision (their Markdown shows 4 significant digits:
# the GT errors of converged IK are micrometres, rounding to mm would show 0).

def alignment_table(outcomes: Iterable[Outcome]) -> tuple[list[str], list[list]]:
    """Per row: the error without and with SE(3) alignment, and the RMSE of the RPE (m)."""
    header = ["row", "min", "max", "mean", "RMSE", "min se3", "max se3", "mean se3", "RMSE se3", "RMSE(RPE)"]
    rows = []
    for o in outcomes:
        none, se3 = _stats(o, "none"), _stats(o, "se3")
        rows.append([o.spec.row] + [float(none[k]) for _, k in ERROR_COLUMNS]
                    + [float(se3[k]) for _, k in ERROR_COLUMNS]
                    + [float(o.result["ape"]["none"]["rpe"]["translation"]["rmse"])])
    return header, rows


def residual_table(outcomes: Iterable[Outcome]) -> tuple[list[str], list[list]]:
    """Per row: the IK residual |FK(q) - target| (m), clamped targets, IK rounds, solver failures."""
    header = ["row", "IK", "steps", "median m", "p95 m", "max m", "targets clamped", "mean IK rounds", "solver failures"]
    rows = []
    for o in outcomes:
        im = o.result["imitation"]
        rows.append([o.spec.row, IK_LABELS[o.spec.ik], int(len(im.residuals)), float(np.median(im.residuals)),
                     float(np.percentile(im.residuals, 95)), float(im.residuals.max()),
                     int(im.clamped.sum()), round(float(im.rounds.mean()), 2), int(o.result["ik_failures"])])
    return header, rows


def _thesis_reference(o: Outcome, thesis_table, columns: Sequence[str]) -> list:
    """``[thesis row, its cells in columns...]`` of the row ``o`` is compared with, all None where
    the thesis has no such row."""
    ref = o.spec.thesis_row
    if ref not in thesis_table.row_names:
        return [None] * (1 + len(columns))
    return [ref] + [thesis_table.cell(ref, c) for c in columns]


def thesis_comparison(outcomes: Iterable[Outcome], thesis_table) -> tuple[list[str], list[list]]:
    """Each regenerated row (no alignment) beside the thesis row it is compared with: the same
    robot's, or the Sawyer's for a stand-in robot (a reference only: the robots differ)."""
    header = ["row", "IK", "Min", "Max", "Mean", "RMSE", "thesis row", "thesis Min", "thesis Max", "thesis Mean",
              "thesis RMSE"]
    rows = []
    for o in outcomes:
        st = _stats(o, "none")
        rows.append([o.spec.row, IK_LABELS[o.spec.ik]] + [float(st[k]) for _, k in ERROR_COLUMNS]
                    + _thesis_reference(o, thesis_table, [c for c, _ in ERROR_COLUMNS]))
    return header, rows


def clock_table(outcomes: Iterable[Outcome], thesis_table, max_dt: float = 0.02) -> tuple[list[str], list[list]]:
    """The thesis-named rows (:func:`thesis_ik`) scored against the hand on its two clocks.

    A ``/tf`` dump stamps each hand pose twice: the message header (the mocap's time, which the
    rows, the keypoint estimate and the published loader use) and ``%time``, when it was recorded
    (``receive_stamps`` of :func:`thesis_lib.data.simitate.read_tf_csv`), 78-85 ms later on the
    examples. Per row: the median offset of the two clocks (s), the Table 7.3 error (m, no
    alignment) against the hand on its header stamps (the row's cells), the same end effector
    against the hand on the recording clock, and the thesis's row. A hand without a recording clock
    (the synthetic stand-in) gets None there.
    """
    from ..metrics.trajectory import Trajectory, evaluate

    header = ["row", "clock offset s", "Mean", "RMSE", "Mean (recorded)", "Max (recorded)", "RMSE (recorded)",
              "thesis row", "thesis Mean", "thesis Max", "thesis RMSE"]
    rows = []
    for o in outcomes:
        if o.spec.ik != thesis_ik(o.spec.input):
            continue
        hand, im = o.sequence.hand, o.result["imitation"]
        st = _stats(o, "none")
        recorded = [None] * 4
        if "receive_stamps" in hand.extra:
            if len(hand.extra["receive_stamps"]) != hand.n_frames:
                raise ValueError(f"{o.sequence.name}: {len(hand.extra['receive_stamps'])} recording times for "
                                 f"{hand.n_frames} hand poses (a crop must cut receive_stamps too)")
            gt = Trajectory.from_positions(hand.extra["receive_stamps"], hand.data[:, :3], name="hand (recorded)")
            ee = Trajectory.from_positions(im.stamps, im.ee_positions, name="end effector")
            t = evaluate(gt, ee, alignment="none", max_dt=max_dt, metrics=("ape",))["ape"]["translation"]
            offset = float(np.median(hand.extra["receive_stamps"] - hand.extra["stamps"]))
            recorded = [offset, float(t["mean"]), float(t["max"]), float(t["rmse"])]
        rows.append([o.spec.row, recorded[0], float(st["mean"]), float(st["rmse"])] + recorded[1:]
                    + _thesis_reference(o, thesis_table, ("Mean", "Max", "RMSE")))
    return header, rows


def clock_gaps(header: Sequence[str], rows: Iterable[Sequence]) -> dict[str, tuple[float, int]]:
    """Per clock of :func:`clock_table` (``"header"``, ``"recording"``): the mean |ours - thesis| of
    the Mean column (m) and the number of rows that have both; a clock no row has is left out."""
    col = {h: i for i, h in enumerate(header)}
    rows = list(rows)
    out = {}
    for clock, key in (("header", "Mean"), ("recording", "Mean (recorded)")):
        gaps = [abs(r[col[key]] - r[col["thesis Mean"]]) for r in rows
                if r[col[key]] is not None and r[col["thesis Mean"]] is not None]
        if gaps:
            out[clock] = (sum(gaps) / len(gaps), len(gaps))
    return out


# -- the effect metric on a place task (Sec. 7.4.1, synthetic scenes) -------------------------

EFFECT_KEYS = ("ape_translation_m", "ape_rotation_rad", "rpe_translation_mean_m", "rpe_rotation_mean_rad",
               "place_ik_residual_m")


def effect_table(robots: Sequence, camera_pose: np.ndarray, *, seed: int = 0, n_scenes: int = 1,
                 iterations: int = 50, tolerance: float = 1e-4) -> tuple[list[str], list[list]]:
    """Per robot: the effect metric after the place task, averaged over ``n_scenes`` seeded
    synthetic scenes (:func:`thesis_lib.sim.imitation.place_task`); always synthetic."""
    from ..sim.imitation import place_task

    header = ["robot", "scenes", "APE m", "APE rad", "RPE m (mean over objects)", "RPE rad", "IK residual m"]
    rows = []
    for spec in robots:
        rs = [place_task(spec, camera_pose, seed=seed + k, iterations=iterations, tolerance=tolerance)
              for k in range(n_scenes)]
        rows.append([spec.name, n_scenes] + [float(np.mean([r[k] for r in rs])) for k in EFFECT_KEYS])
    return header, rows


def sequence_skips(skipped: Iterable) -> list[str]:
    """Skipped files as ``"<file name>: <where>: <what>"`` (no absolute paths in the record);
    ``skipped`` holds a LoadResult's ``(path, message)`` pairs or DatasetFormatErrors."""
    out = []
    for e in skipped:
        path, message = (e.path, str(e)) if hasattr(e, "path") else e
        out.append(message.replace(str(path), Path(path).name, 1))
    return out


__all__ = ["ImitationSpec", "ImitationConfig", "Outcome", "INPUTS", "IK_MECHANISMS", "IK_LABELS", "ERROR_COLUMNS",
           "motion_label", "load_sequences", "sequence_table", "keypoint_error_table", "example_records",
           "sequence_records", "overview_cells", "available_ik_mechanisms", "thesis_ik", "row_name", "row_specs",
           "execute", "cells", "run", "alignment_table", "residual_table", "thesis_comparison", "clock_table", "clock_gaps", "effect_table",
           "sequence_skips"]
