"""Pool one table row that several parts trained, each on its own seeds.

A row whose seeds together take longer than the hour a part may take is split over parts that
differ only in their ``seeds`` parameter (e.g. ``sparse-skeleton-ais-s0`` .. ``-s2`` in
``params/default/02_cnn_action_recognition.yaml``). Each part writes the row's cells with its own
count, mean and sample std; :func:`pool_seed_shards` merges them into one cell over the union of the
seeds, exactly: the union's mean is the count-weighted mean, and its sample variance follows from
each part's count, mean and sample variance (within-part plus between-part sums of squares).

Pooled only on evidence, never by name: the same (table, row, column) from two or more notebooks,
all ``result`` cells of one unit and data source, each written by an executed notebook under
``notebooks/`` whose recorded parameters (``metadata.thesis_lib.parameters``) name the seeds the
cell ran, as many as the cell counts, and no seed in two of those lists. A cell's seeds are its
part's ``seeds``, except for the Table 3.4 rows that Table 3.11 does not repeat, which notebook 02
runs on ``non_headline_seeds`` where that is not null (the notebook's own rule, from
:func:`thesis_lib.experiments.signal_images.headline_rows`): so a part that trained such a row on
seed 0 beside the headline rows on seeds 0-2 pools with parts that add seeds 1 and 2. Anything else
stays a duplicate, which :func:`thesis_lib.thesis.compare.build_comparisons` warns about, with the
reason it was not pooled.
"""

from __future__ import annotations

import functools
import json
import math
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # compare imports this module; the type alone flows back
    from .compare import RegeneratedCell


REDUCED_SEEDS = "non_headline_seeds"  # notebook 02: the seeds of the rows Table 3.11 does not repeat


def _int_list(value) -> bool:
    return isinstance(value, list) and all(isinstance(s, int) and not isinstance(s, bool) for s in value)


def recorded_seed_parameters(root: Path, notebook: str) -> dict[str, tuple[int, ...] | None] | None:
    """``seeds`` and :data:`REDUCED_SEEDS` (None where null or absent) as the executed
    ``root/notebooks/<notebook>.ipynb`` ran with them, or None when there is no such notebook, it
    records no parameters, or ``seeds`` is not a list of ints."""
    path = root / "notebooks" / f"{notebook}.ipynb"
    try:
        meta = json.loads(path.read_text(encoding="utf-8")).get("metadata", {})
    except (OSError, ValueError):
        return None
    parameters = meta.get("thesis_lib", {}).get("parameters", {})
    if not _int_list(parameters.get("seeds")):
        return None
    reduced = parameters.get(REDUCED_SEEDS)
    return {"seeds": tuple(parameters["seeds"]), REDUCED_SEEDS: tuple(reduced) if _int_list(reduced) else None}


@functools.cache
def _reduced_rows() -> frozenset[tuple[str, str]]:
    """(table, row) of the rows notebook 02 runs on :data:`REDUCED_SEEDS`; imported only when asked,
    as the experiment module brings torch."""
    from ..experiments import signal_images as si

    return frozenset(("3.4", s.row) for s in si.TABLE_ROWS["3.4"] if s.row not in si.headline_rows("3.4"))


def cell_seeds(table: str, row: str, parameters: dict[str, tuple[int, ...] | None]) -> tuple[int, ...]:
    """The seeds a part with these recorded ``parameters`` ran ``row`` of ``table`` on, by the
    notebook's rule (module docstring)."""
    reduced = parameters.get(REDUCED_SEEDS)
    if reduced is not None and (table, row) in _reduced_rows():
        return reduced
    return parameters["seeds"]


def pooled_mean_std(parts: list[tuple[int, float, float | None]]) -> tuple[float, float]:
    """Mean and sample std (ddof 1) of the union of groups given as (count, mean, sample std).

    A group of one has no spread (its std may be None or 0); the union of one sample has std 0, as
    the notebooks write a single seed's.
    """
    n = sum(k for k, _, _ in parts)
    if n < 1 or any(k < 1 for k, _, _ in parts):
        raise ValueError(f"every group needs at least one sample: counts {[k for k, _, _ in parts]}")
    mean = sum(k * m for k, m, _ in parts) / n
    if n == 1:
        return mean, 0.0
    within = sum((k - 1) * (s or 0.0) ** 2 for k, _, s in parts)
    between = sum(k * (m - mean) ** 2 for k, m, _ in parts)
    return mean, math.sqrt((within + between) / (n - 1))


def _shard_seeds(cells: list[RegeneratedCell], parameters: dict[str, dict[str, tuple[int, ...] | None] | None]
                 ) -> dict[str, tuple[int, ...]] | str:
    """Each cell's notebook mapped to the seeds its cell ran when the cells may be pooled, else the
    reason they may not."""
    if len({c.notebook for c in cells}) < len(cells):
        return "two of them come from one notebook"
    if {c.kind for c in cells} != {"result"}:
        return "not all are result cells"
    if len({c.unit for c in cells}) > 1 or len({c.source for c in cells}) > 1:
        return "their units or data sources differ"
    seeds = {}
    for c in cells:
        if parameters[c.notebook] is None:
            return f"{c.notebook}'s executed notebook records no `seeds` parameter"
        found = cell_seeds(c.table, c.row, parameters[c.notebook])
        if not c.seeds.isdigit() or int(c.seeds) != len(found):
            return f"{c.notebook}'s cell counts {c.seeds!r} seeds, its parameters give the row {len(found)}"
        seeds[c.notebook] = found
    listed = [s for found in seeds.values() for s in found]
    if len(set(listed)) < len(listed):
        return f"their `seeds` parameters overlap ({sorted(listed)})"
    return seeds


def pool_seed_shards(cells: list[RegeneratedCell], root: Path) -> tuple[list[RegeneratedCell], list[str]]:
    """The cells with each pool of seed shards merged into one cell (in the place of its first
    shard), and one warning per duplicate that could not be pooled, saying why; other cells unchanged."""
    groups: dict[tuple[str, str, str], list[RegeneratedCell]] = {}
    for c in cells:
        groups.setdefault((c.table, c.row, c.column), []).append(c)
    parameters = {c.notebook: recorded_seed_parameters(root, c.notebook)
                  for group in groups.values() if len(group) > 1 for c in group}
    out, warnings = [], []
    for c in cells:
        group = groups[(c.table, c.row, c.column)]
        if len(group) == 1:
            out.append(c)
            continue
        if c is not group[0]:
            continue  # emitted with its group's first cell
        seeds = _shard_seeds(group, parameters)
        if isinstance(seeds, str):
            warnings.append(f"Table {c.table}, row {c.row!r}, column {c.column!r}: {len(group)} cells "
                            f"({', '.join(g.origin for g in group)}) not pooled as seed shards: {seeds}")
            out.extend(group)
            continue
        group = sorted(group, key=lambda g: seeds[g.notebook])  # the parts named in seed order
        mean, std = pooled_mean_std([(int(g.seeds), g.value, g.std) for g in group])
        shards = ", ".join(f"{g.notebook} (seeds {', '.join(map(str, seeds[g.notebook]))})" for g in group)
        notes = list(dict.fromkeys(g.note for g in group if g.note))
        out.append(replace(
            group[0], value=mean, std=std, seeds=str(sum(int(g.seeds) for g in group)),
            note="; ".join(notes + [f"seeds pooled over {len(group)} parts: {shards}"]),
            revision=", ".join(sorted({g.revision for g in group})),
            notebook=", ".join(g.notebook for g in group),
            origin=" + ".join(g.origin for g in group)))
    return out, warnings


__all__ = ["REDUCED_SEEDS", "cell_seeds", "pool_seed_shards", "pooled_mean_std", "recorded_seed_parameters"]
