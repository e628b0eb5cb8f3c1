"""A run's log folder, replaced rather than appended to when the run is repeated.

``results/<profile>/logs/`` is committed, so a regeneration trains into folders that already
hold the previous run's ``metrics.csv``, ``hparams.yaml``, ``result.json`` and checkpoints.
Lightning's CSV logger then warns ("Experiment logs directory ... exists and is not empty"),
the warning lands in the executed notebook, and a stale checkpoint could be picked up by a
``ModelCheckpoint`` that monitors the same metric. A rerun is a new record of the run, so the
files a run writes are removed first; anything else in the folder is left alone.
"""
from __future__ import annotations

import os
import shutil
from pathlib import Path

# What one run writes into its folder: the CSV logger's two files, the run's summary, the
# checkpoints of validation selection.
RUN_FILES = ("metrics.csv", "hparams.yaml", "result.json")
RUN_DIRS = ("checkpoints",)


def fresh_run_dir(run_dir: str | Path) -> Path:
    """Remove the previous run's files from ``run_dir`` (created if missing) and return it.

    Only the launching process (rank 0) removes: under DDP the other ranks start later and
    must not delete what rank 0 has begun to write.
    """
    run_dir = Path(run_dir)
    if int(os.environ.get("LOCAL_RANK", 0)) != 0 or int(os.environ.get("NODE_RANK", 0)) != 0:
        return run_dir
    for name in RUN_FILES:
        (run_dir / name).unlink(missing_ok=True)
    for name in RUN_DIRS:
        if (run_dir / name).is_dir():
            shutil.rmtree(run_dir / name, ignore_errors=True)
    run_dir.mkdir(parents=True, exist_ok=True)
    return run_dir
