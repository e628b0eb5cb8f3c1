"""Notebook parameters: one base per notebook, small per-profile overrides, one schema.

* ``params/NN_name.yaml``: every parameter of notebook ``NN_name`` with its default (the values
  of the ``default`` profile) and a comment on why.
* ``params/<profile>/NN_name.yaml``: a comment on what the profile is for, ``profile: <name>``
  (so ``papermill -f params/NN.yaml -f params/<profile>/NN.yaml`` runs it), and only the keys
  that differ from the base.
* :data:`SCHEMAS`: one dataclass per notebook naming each parameter's type, plus the data
  folders the notebook reads (``DATASETS`` needed in a real-data run, ``OPTIONAL_DATASETS``
  read where present). The fields mirror the notebook's ``parameters`` cell (a test checks it).

:func:`load_params` merges base and override and validates the result against the schema: an
unknown or misspelt key, a missing key or a value of the wrong type is a :class:`ParamsError`
that names the key, the file and, for a misspelling, the closest valid key.

Parts. A notebook whose run is longer than a session (about an hour on the default CPU) is split
into parts: its base or profile file maps part names to parameter overrides,
``parts: {utd: {tables: ["5.3"]}, rest: {tables: ["5.1", "5.4"]}}``, and the runner executes it once
per part, as ``NN_name.<part>`` with ``part`` set (:func:`load_parts`). Each part is skipped,
timed and recorded on its own, so one hour-long part can be regenerated without the others. A
notebook with parts has a ``part`` field (None when run by hand) and names its outputs by it.

Pooling parts. A notebook whose schema has a :data:`POOL` field may give a part the names of
earlier parts whose outputs it reads, ``pool: [skeleton-s0, skeleton-s1]``: e.g. a table over
three seeds that three parts trained. The runner runs it after them, and again whenever one of
them has run again (:mod:`thesis_lib.regenerate`); :func:`load_parts` checks that every name is a
part defined before it, so the parts' file order is an order to run them in.
"""

from __future__ import annotations

import dataclasses
import difflib
import re
import types
import typing
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar, Literal, Union

import yaml

from .config import PROFILES, REPO_ROOT, check_profile

PARAMS_DIR = REPO_ROOT / "params"
PARTS = "parts"  # the runner's key (not a notebook parameter): part name -> overrides
POOL = "pool"    # a part's parameter (where its schema has one): earlier parts whose outputs it reads
PART_NAME = re.compile(r"^[a-z0-9][a-z0-9-]*$")  # becomes a file name: NN_name.<part>.ipynb
Profile = Literal["smoke", "default", "thesis"]


class ParamsError(ValueError):
    """A parameters file does not match its notebook's schema."""


@dataclass(frozen=True)
class NotebookParams:
    """The fields every notebook has (the runner sets profile, data_root and results_base)."""

    profile: Profile
    data_root: str | None
    results_base: str | None
    seed: int
    require_real: bool  # absent real data is an error (thesis profile), not a synthetic stand-in

    DATASETS: ClassVar[tuple[str, ...]] = ()           # folders under the data root it needs
    OPTIONAL_DATASETS: ClassVar[tuple[str, ...]] = ()  # folders it reads where present

    @classmethod
    def needs(cls, params: dict) -> tuple[str, ...]:
        """The folders a run with ``params`` needs (checked where ``require_real``)."""
        return tuple(cls.DATASETS)


@dataclass(frozen=True)
class Datasets(NotebookParams):
    """00_datasets: the dataset overview (Tables 3.2, 7.2, the protocol split sizes)."""

    synthetic_scale: float

    DATASETS = ("utd_mhad", "ntu_rgbd", "pku_mmd", "simitate")
    # BasicMotions also ships inside the aeon wheel; ARIL is not redistributable (synthetic CSI).
    OPTIONAL_DATASETS = ("basic_motions", "aril")


@dataclass(frozen=True)
class Representations(NotebookParams):
    """01_representations: every signal representation drawn on real samples."""

    sparse_size: int
    run_benchmark: bool
    benchmark_samples: int

    DATASETS = ("utd_mhad", "ntu_rgbd", "pku_mmd", "simitate")


@dataclass(frozen=True)
class CnnActionRecognition(NotebookParams):
    """02_cnn_action_recognition: Chapter 3, signal images classified by EfficientNet."""

    part: str | None  # set by the runner from the profile's parts (None: the whole notebook)
    allow_synthetic: bool  # an absent dataset runs its synthetic stand-in (marked) instead of failing
    seeds: list[int]
    non_headline_seeds: list[int] | None
    image_size: dict[str, int]
    epochs: int | None
    optimizer: Literal["sgd", "adam", "adamw"]
    lr: float
    lr_step_epochs: int | None
    schedule: Literal["step", "onecycle"]
    weight_decay: float
    arch: str
    batch_size: int
    selection: Literal["last", "val"]
    val_fraction: float
    recalibrate_bn: bool
    early_stopping_patience: int
    utd_per_class: int | None
    ais: bool
    rows: list[str] | None  # the Table 3.4 rows to train (None: all 12)
    fused_scaling: Literal["whole_image", "per_modality"]  # representations.scaling.FUSED_SCALINGS
    fused_ablation_seeds: list[int]  # the fused-scaling ablation after the search ([]: none)
    tables: list[str]
    other_per_class: int | None
    other_seeds: list[int]
    other_epochs: int | None
    other_image_size: dict[str, int]
    synthetic_scale: dict[str, float]
    num_workers: int
    accelerator: str
    devices: int | str | list[int]
    strategy: str
    num_nodes: int
    weights_path: str | None
    cache_dir: str | None
    threads: int | None  # torch CPU threads (None: torch's default)
    recipes: list[dict[str, Any]]
    basic_motions: bool
    basic_motions_seeds: list[int]
    basic_motions_baselines: list[str]

    DATASETS = ("utd_mhad",)  # Table 3.4
    #: The folder each further table reads (registry.spec(...).folder; a test keeps them equal).
    TABLE_FOLDERS: ClassVar[dict[str, str]] = {
        "3.3": "ntu_rgbd", "3.5": "aril", "3.6": "simitate", "3.7": "etri_activity3d", "3.8": "toyota_smarthome",
        "3.9": "uav_human", "3.10": "kinetics_skeleton"}
    OPTIONAL_DATASETS = tuple(TABLE_FOLDERS.values()) + ("basic_motions",)

    @classmethod
    def needs(cls, params: dict) -> tuple[str, ...]:
        """Table 3.4's folder, each further table's, and BasicMotions' where asked for: the
        thesis profile refuses to stand in for any of them."""
        extra = [cls.TABLE_FOLDERS[t] for t in params.get("tables", ()) if t in cls.TABLE_FOLDERS]
        if params.get("basic_motions"):
            extra.append("basic_motions")
        return tuple(dict.fromkeys([*cls.DATASETS, *extra]))


@dataclass(frozen=True)
class Simitate(NotebookParams):
    """06_simitate: Chapter 7, imitation of the basic motions by simulated robots."""

    sequences: list[str] | None
    robots: list[str]
    sawyer_urdf: str | None
    ik_iterations: int
    ik_tolerance: float
    max_dt: float
    rho: float
    place_seeds: int

    DATASETS = ("simitate",)


@dataclass(frozen=True)
class OneShotDml(NotebookParams):
    """04_one_shot_dml: Chapter 5, one-shot recognition by deep metric learning."""

    part: str | None  # set by the runner from the profile's parts (None: the whole notebook)

    allow_synthetic: bool  # an absent dataset runs its synthetic stand-in (marked) instead of failing
    tables: list[str]  # the Chapter-5 tables to run ("5.1" .. "5.10")
    rows_per_table: int | None  # the first n rows of each table (None: all)
    seeds: list[int]  # seeds of Table 5.3's skeleton column (mean and std over them)
    other_seeds: list[int]  # seeds of every other cell
    draws: list[int]  # random class draws (one_shot.draw_split seeds) beside the fixed rule
    draw_tables: list[Literal["5.3", "5.4"]]  # the tables whose cells with a class choice get the draws
    draw_columns: list[str]  # the columns of those tables that get them
    recipes: list[dict[str, Any]]  # candidate CPU recipes (one_shot.Recipe fields); []: the fixed recipe
    search_val_classes: int  # auxiliary classes held out per search draw
    search_draws: list[int]  # held-out class draws of the search
    modality_search: bool  # the fused-scaling and inertial size and scaling tables (with the search's choice where it runs)
    modality_search_draws: list[int]  # held-out class draws of the fused-scaling and inertial size and scaling tables
    fused_scaling: Literal["whole_image", "per_modality"]  # the fused column's images (representations.scaling)
    inertial_search_sizes: list[int]  # image sizes tried on inertial images after the search ([]: none)
    modality_image_size: dict[str, int]  # image size by training modality where not image_size
    inertial_scaling: Literal["whole_image", "per_sensor"]  # the inertial images (one_shot.INERTIAL_SCALINGS)
    epochs_search_sizes: list[int]  # auxiliary-set sizes K at which the recipe's epochs are measured ([]: none)
    epochs_search_candidates: list[int]  # the epochs tried at each size
    epochs_search_modalities: list[Literal["skeleton", "inertial", "fused"]]  # the images they are tried on
    epochs_by_auxiliary: dict[str, dict[int, int]]  # {modality: {K: epochs}}: runs on at most K classes
    trunk: str  # "resnet18" or "efficientnet_lite0/1/2"
    weights_path: str | None  # "imagenet" (Lite wheels), a local state dict, or None (random init)
    image_size: int
    epochs: int
    optimizer: Literal["rmsprop", "adamw", "adam", "sgd"]
    lr: float
    schedule: Literal["none", "one_cycle", "cosine"]
    batch_size: int
    m_per_class: int
    selection: Literal["last", "val"]
    val_classes: int
    recalibrate_bn: bool
    evaluate_on: str  # "embedding", "trunk" or "trunk.<submodule>": what the 1-NN compares (MetricLearningConfig checks it)
    report_readouts: list[str]  # read-outs scored beside evaluate_on on the same models, reported only (same forms)
    utd_per_class: int | None
    ntu_scale: float
    ntu_per_class: int | None
    umap_figures: bool
    threads: int | None  # torch CPU threads (None: torch's default)
    num_workers: int
    accelerator: str
    devices: int | str | list[int]

    DATASETS = ("utd_mhad",)  # Tables 5.3-5.5; NTU-120 and Simitate fall back to (marked) stand-ins
    OPTIONAL_DATASETS = ("ntu_rgbd", "simitate")


@dataclass(frozen=True)
class FusionGcn(NotebookParams):
    """03_fusion_gcn: Chapter 4, Fusion-GCN on UTD-MHAD (Tables 4.1-4.3)."""

    part: str | None  # set by the runner from the profile's parts (None: the whole notebook)
    pool: list[str] | None  # earlier parts whose saved runs this part pools (it trains nothing)

    allow_synthetic: bool  # an absent UTD-MHAD runs its synthetic stand-in (marked) instead of failing
    synthetic_scale: float
    per_class: int | None
    rows: list[str]
    seeds: list[int]
    other_seeds: list[int]
    frames: int
    pad: Literal["loop", "zero", "resample"]
    imu_pad: Literal["loop", "zero", "resample"]
    imu_scale: Literal["raw", "standardise"]
    centre: bool
    rotate: bool
    epochs: int | None
    restart_epochs: int | None
    batch_size: int
    lr: float
    weight_decay: float
    precision: Literal["32-true", "bf16-mixed"]
    selection: Literal["last", "val"]
    val_fraction: float
    channels: list[int] | None
    probe: bool
    probe_frames: int
    probe_epochs: int
    probe_folds: int | None
    num_workers: int
    accelerator: str
    devices: int | str | list[int]
    strategy: str

    DATASETS = ("utd_mhad",)


@dataclass(frozen=True)
class DetrSegmentation(NotebookParams):
    """05_detr_segmentation: Chapter 6, DETR on skeleton images of PKU-MMD (Tables 6.1-6.6)."""

    part: str | None  # set by the runner from the profile's parts (None: the whole notebook)

    protocol: Literal["cross_view", "cross_subject"]  # the thesis: cross-view
    tables: list[str]  # the Chapter-6 tables to run ("6.1" .. "6.5"; 6.6 follows from 6.3/6.4)
    rows: Literal["headline", "ablation"] | None  # of those tables: the headline rows, the others, or all (None)
    max_train_videos: int | None  # the first n training videos of the protocol (None: all present)
    max_test_videos: int | None
    val_fraction: float  # recordings carved from the training videos for the validation probes
    height: int  # image rows after resizing (the thesis: the representation's own 126-546 px)
    frames_per_px: float  # frames per image column (1: one column per frame, as the thesis)
    backbone: Literal["small", "lite0", "lite1", "lite2"]
    pretrained: bool  # Lite backbones: ImageNet weights of the installed wheel
    d_model: int
    nheads: int
    enc_layers: int
    dec_layers: int
    dim_feedforward: int
    dropout: float
    num_queries: int
    aux_loss: bool
    dn_groups: int  # query denoising (DN-DETR) groups in training; 0: plain DETR
    two_stage: bool  # queries from encoder-token proposals (models.detr); the thesis: plain DETR
    probe_variants: list[dict[str, Any]]  # model variants compared on the validation split ([]: none)
    probe_epochs: int  # epochs of each probe variant
    epochs: int
    headline_epochs: int | None  # epochs of the rows 6.3 pva and 6.4 2×pa both (None: epochs)
    crops_per_video: int
    window: int | None  # columns per training crop and inference window (None: whole videos)
    batch_size: int
    lr: float
    lr_backbone: float
    weight_decay: float
    warmup_steps: int
    grad_clip: float
    loss_ce: float
    loss_l1: float
    loss_giou: float
    eos_coef: float
    nms_iou: float
    framewise: bool  # the frame-wise TCN baseline row (not in the thesis)
    timeline_videos: int
    threads: int | None  # torch CPU threads (None: torch's default)
    device: str
    cache_dir: str | None

    DATASETS = ("pku_mmd",)


#: notebook stem -> its schema; a new chapter adds its notebook here.
SCHEMAS: dict[str, type[NotebookParams]] = {
    "00_datasets": Datasets,
    "01_representations": Representations,
    "02_cnn_action_recognition": CnnActionRecognition,
    "03_fusion_gcn": FusionGcn,
    "04_one_shot_dml": OneShotDml,
    "05_detr_segmentation": DetrSegmentation,
    "06_simitate": Simitate,
}


def base_path(notebook: str) -> Path:
    return PARAMS_DIR / f"{notebook}.yaml"


def override_path(notebook: str, profile: str) -> Path:
    return PARAMS_DIR / check_profile(profile) / f"{notebook}.yaml"


def schema(notebook: str) -> type[NotebookParams]:
    if notebook not in SCHEMAS:
        raise ParamsError(f"no parameter schema for notebook {notebook!r}; add a dataclass to "
                          f"thesis_lib.params.SCHEMAS (known: {sorted(SCHEMAS)})")
    return SCHEMAS[notebook]


def fields(notebook: str) -> dict[str, Any]:
    """Parameter name -> type of one notebook's schema, in declaration order."""
    cls = schema(notebook)
    hints = typing.get_type_hints(cls)
    return {f.name: hints[f.name] for f in dataclasses.fields(cls)}


def load_params(notebook: str, profile: str) -> dict:
    """The validated parameters of ``notebook`` in ``profile``: base merged with the profile's override."""
    return _load(notebook, profile)[0]


def load_parts(notebook: str, profile: str) -> dict[str, dict]:
    """Part name -> its full validated parameters (``part`` set), in file order; ``{}`` for one run.

    The profile's ``parts`` replaces the base's. Every override is checked like a parameters
    file's keys; a notebook without a ``part`` field cannot have parts.
    """
    params, types_, (path, parts) = _load(notebook, profile)
    if not parts:
        return {}
    if "part" not in types_:
        raise ParamsError(f"{path}: {PARTS} given, but notebook {notebook!r} has no 'part' parameter")
    if not isinstance(parts, dict):
        raise ParamsError(f"{path}: {PARTS} must map part names to parameter overrides")
    settable = {k: t for k, t in types_.items() if k not in ("profile", "part")}  # the runner sets those
    out = {}
    for name, overrides in parts.items():
        if not isinstance(name, str) or not PART_NAME.match(name):
            raise ParamsError(f"{path}: part name {name!r} must be lower-case letters, digits and '-'")
        if not isinstance(overrides, dict):
            raise ParamsError(f"{path}: part {name!r} must map parameter names to values")
        _check_keys(path, overrides, settable, where=f"part {name!r}: ")
        out[name] = {**params, **overrides, "part": name}
        pooled = out[name].get(POOL) or []
        unknown = [p for p in pooled if p not in out or p == name]
        if unknown:
            raise ParamsError(f"{path}: part {name!r}: {POOL} names {unknown}, not parts defined before it "
                              f"(before it: {list(out)[:-1]})")
    return out


def _load(notebook: str, profile: str) -> tuple[dict, dict[str, Any], tuple[Path, Any]]:
    """Read base and override once: the validated parameters, the schema's types, and
    ``(file, parts)`` of the ``parts`` that applies (the override's, else the base's; None)."""
    check_profile(profile)
    types_ = fields(notebook)
    base_file, override_file = base_path(notebook), override_path(notebook, profile)
    base = _read(base_file)
    override = _read(override_file)
    own_parts = PARTS in override  # a profile's parts (even empty) replace the base's
    base_parts, override_parts = base.pop(PARTS, None), override.pop(PARTS, None)
    for path, doc in ((base_file, base), (override_file, override)):
        _check_keys(path, doc, types_)
    missing = [k for k in types_ if k not in base]
    if missing:
        raise ParamsError(f"{base_file}: missing parameter(s) {missing} (the base gives every parameter a default)")
    if override.get("profile", profile) != profile:
        raise ParamsError(f"{override_file}: profile {override['profile']!r}, but the file is for {profile!r}")
    parts = (override_file, override_parts) if own_parts else (base_file, base_parts)
    return {**base, **override, "profile": profile}, types_, parts


def _check_keys(path: Path, doc: dict, types_: dict[str, Any], where: str = "") -> None:
    """Every key of ``doc`` is one of ``types_`` (else an error naming the closest) and of its type."""
    for key, value in doc.items():
        if key not in types_:
            close = difflib.get_close_matches(str(key), types_, n=1, cutoff=0.0)
            raise ParamsError(f"{path}: {where}unknown parameter {key!r}"
                              + (f" (did you mean {close[0]!r}?)" if close else ""))
        _check(path, key, value, types_[key])


def _read(path: Path) -> dict:
    if not path.exists():
        raise ParamsError(f"{path}: missing parameters file")
    with open(path) as f:
        doc = yaml.safe_load(f)
    if doc is None:
        return {}
    if not isinstance(doc, dict):
        raise ParamsError(f"{path}: expected a mapping of parameter names to values, got {type(doc).__name__}")
    return doc


def _check(path: Path, key: str, value: Any, tp: Any) -> None:
    if _is(value, tp):
        return
    hint = ""
    if isinstance(value, str) and _is(_float_or_none(value), tp):
        hint = " (YAML reads a number like 1e-4 as a string; write 1.0e-4)"
    raise ParamsError(f"{path}: parameter {key!r} must be {_name(tp)}, got {type(value).__name__} {value!r}{hint}")


def _float_or_none(text: str):
    try:
        return float(text)
    except ValueError:
        return None


def _is(value: Any, tp: Any) -> bool:
    origin, args = typing.get_origin(tp), typing.get_args(tp)
    if tp is Any:
        return True
    if tp is type(None):
        return value is None
    if origin in (Union, types.UnionType):
        return any(_is(value, a) for a in args)
    if origin is Literal:
        return value in args
    if tp is bool:
        return isinstance(value, bool)
    if tp is int:
        return isinstance(value, int) and not isinstance(value, bool)
    if tp is float:  # an integer is a valid float (lr: 1)
        return isinstance(value, (int, float)) and not isinstance(value, bool)
    if tp is str:
        return isinstance(value, str)
    if origin is list:
        return isinstance(value, list) and all(_is(v, args[0]) for v in value)
    if origin is dict:
        return isinstance(value, dict) and all(_is(k, args[0]) and _is(v, args[1]) for k, v in value.items())
    raise TypeError(f"unsupported schema type {tp!r}")


def _name(tp: Any) -> str:
    origin, args = typing.get_origin(tp), typing.get_args(tp)
    if tp is type(None):
        return "null"
    if origin in (Union, types.UnionType):
        return " or ".join(_name(a) for a in args)
    if origin is Literal:
        return "one of " + ", ".join(repr(a) for a in args)
    if origin in (list, dict):
        return f"{origin.__name__}[{', '.join(_name(a) for a in args)}]"
    return getattr(tp, "__name__", str(tp))


assert set(typing.get_args(Profile)) == set(PROFILES)  # one list of profiles (config.PROFILES)
