"""Shared fixtures: the real data root (../shared/data or THESIS_DATA_ROOT), and the committed tables.

Tests that need real files use ``real_dataset("utd_mhad")``. Where the folder is absent they
skip with the reason, except under CI (``CI=true``), where a missing dataset is a failure.
"""

import csv
import os

import pytest

from thesis_lib.config import REPO_ROOT, dataset_dir


@pytest.fixture(scope="session")
def real_dataset():
    def get(name: str):
        path = dataset_dir(name)
        if path is None:
            msg = f"real dataset '{name}' not found under the data root (set THESIS_DATA_ROOT)"
            if os.environ.get("CI", "").lower() == "true":
                pytest.fail(msg)
            pytest.skip(msg)
        return path

    return get


@pytest.fixture
def one_thread():
    """One intra-op torch thread for tiny models: with two, a loaded 2-core machine oversubscribes
    (measured 5-20x slower for the tiny networks of the model and training tests)."""
    import torch

    before = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(before)


@pytest.fixture(scope="session")
def committed_table():
    """``committed_table(name)``: the rows (dicts) of ``results/default/tables/<name>.csv`` as committed,
    for tests that check the parameters against a committed record (e.g. a recipe search's choice)."""
    def read(name: str) -> list[dict]:
        with (REPO_ROOT / "results" / "default" / "tables" / f"{name}.csv").open(newline="") as f:
            return list(csv.DictReader(f))

    return read
