"""Profiles, the data root and results paths.

The data root is where the real datasets live (one folder per dataset, e.g. ``utd_mhad/``).
It is resolved, in order, from an explicit argument, the ``THESIS_DATA_ROOT`` environment
variable, and ``../shared/data`` beside the repository. Where none exists the project runs on
its synthetic generators and says so in every result.
"""

from __future__ import annotations

import os
import subprocess
from functools import lru_cache
from pathlib import Path

import yaml

REPO_ROOT = Path(__file__).resolve().parent.parent
PROFILES = ("smoke", "default", "thesis")
DATA_ROOT_ENV = "THESIS_DATA_ROOT"


def data_root(explicit: str | Path | None = None) -> Path | None:
    """The data root folder, or None where no real data is available."""
    for candidate in (explicit, os.environ.get(DATA_ROOT_ENV), REPO_ROOT.parent / "shared" / "data"):
        if candidate:
            path = Path(candidate).expanduser()
            if path.is_dir():
                return path.resolve()
    return None


def dataset_dir(name: str, root: str | Path | None = None) -> Path | None:
    """``<data root>/<name>`` if it exists, else None (the caller then falls back to synthetic)."""
    base = data_root(root)
    if base is None:
        return None
    path = base / name
    return path if path.is_dir() else None


def check_profile(profile: str) -> str:
    if profile not in PROFILES:
        raise ValueError(f"unknown profile {profile!r}; expected one of {PROFILES}")
    return profile


def results_dir(profile: str, base: str | Path | None = None) -> Path:
    """``results/<profile>/`` (or under ``base``)."""
    return Path(base or REPO_ROOT / "results") / check_profile(profile)


def params_path(profile: str, notebook: str) -> Path:
    return REPO_ROOT / "params" / check_profile(profile) / f"{notebook}.yaml"


def load_params(profile: str, notebook: str) -> dict:
    """Parameters of one notebook in one profile (``params/<profile>/<notebook>.yaml``)."""
    path = params_path(profile, notebook)
    if not path.exists():
        return {}
    with open(path) as f:
        params = yaml.safe_load(f) or {}
    if not isinstance(params, dict):
        raise ValueError(f"{path}: expected a mapping of parameter names to values")
    return params


@lru_cache(maxsize=1)
def git_revision() -> str:
    """The current git revision, with ``-dirty`` where the work tree has changes under thesis_lib/."""
    try:
        rev = subprocess.run(["git", "rev-parse", "--short=12", "HEAD"], cwd=REPO_ROOT,
                             capture_output=True, text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--", "thesis_lib", "notebooks", "params"],
                               cwd=REPO_ROOT, capture_output=True, text=True, check=True).stdout.strip()
        return rev + ("-dirty" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
