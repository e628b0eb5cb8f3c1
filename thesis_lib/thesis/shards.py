"""Pool one table row that several parts trained, each on its own seeds.

A row whose seeds together take longer than the hour a part may take is split over parts that
differ only in their ``seeds`` parameter (e.g. ``sparse-skeleton-ais-s0`` .. ``-s2`` in
``params/default/02_cnn_action_recognition.yaml``). Each part writes the row's cells with its own
count, mean and sample std; :func:`pool_seed_shards` merges them into one cell over the union of the
seeds, exactly: the union's mean is the count-weighted mean, and its sample variance follows from
each part's count, mean and sample variance (within-part plus between-part sums of squares).

Pooled only on evidence, never by name: the same (table, row, column) from two or more notebooks,
all ``result`` cells of one unit and data source, each written by an executed notebook under
``notebooks/`` whose recorded parameters (``metadata.thesis_lib.parameters.seeds``) list exactly as
many seeds as its cell counts, and no seed in two of those lists. Anything else stays a duplicate,
which :func:`thesis_lib.thesis.compare.build_comparisons` warns about, with the reason it was not
pooled.
"""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # compare imports this module; the type alone flows back
    from .compare import RegeneratedCell


def recorded_seeds(root: Path, notebook: str) -> tuple[int, ...] | None:
    """The ``seeds`` parameter the executed ``root/notebooks/<notebook>.ipynb`` ran with, or None
    when there is no such notebook, it records no parameters, or ``seeds`` is not a list of ints."""
    path = root / "notebooks" / f"{notebook}.ipynb"
    try:
        meta = json.loads(path.read_text(encoding="utf-8")).get("metadata", {})
    except (OSError, ValueError):
        return None
    seeds = meta.get("thesis_lib", {}).get("parameters", {}).get("seeds")
    if not isinstance(seeds, list) or not all(isinstance(s, int) and not isinstance(s, bool) for s in seeds):
        return None
    return tuple(seeds)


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


def _why_not(cells: list[RegeneratedCell], seeds: dict[str, tuple[int, ...] | None]) -> str | None:
    """None when the cells may be pooled, else the reason they may not."""
    if len({c.notebook for c in cells}) < len(cells):
        return "two of them come from one notebook"
    if {c.kind for c in cells} != {"result"}:
        return "not all are result cells"
    if len({c.unit for c in cells}) > 1 or len({c.source for c in cells}) > 1:
        return "their units or data sources differ"
    for c in cells:
        if seeds[c.notebook] is None:
            return f"{c.notebook}'s executed notebook records no `seeds` parameter"
        if not c.seeds.isdigit() or int(c.seeds) != len(seeds[c.notebook]):
            return (f"{c.notebook}'s cell counts {c.seeds!r} seeds, its `seeds` parameter lists "
                    f"{len(seeds[c.notebook])}")
    listed = [s for c in cells for s in seeds[c.notebook]]
    if len(set(listed)) < len(listed):
        return f"their `seeds` parameters overlap ({sorted(listed)})"
    return None


def pool_seed_shards(cells: list[RegeneratedCell], root: Path) -> tuple[list[RegeneratedCell], list[str]]:
    """The cells with each pool of seed shards merged into one cell (in the place of its first
    shard), and one warning per duplicate that could not be pooled, saying why; other cells unchanged."""
    groups: dict[tuple[str, str, str], list[RegeneratedCell]] = {}
    for c in cells:
        groups.setdefault((c.table, c.row, c.column), []).append(c)
    seeds = {c.notebook: recorded_seeds(root, c.notebook)
             for group in groups.values() if len(group) > 1 for c in group}
    out, warnings = [], []
    for c in cells:
        group = groups[(c.table, c.row, c.column)]
        if len(group) == 1:
            out.append(c)
            continue
        if c is not group[0]:
            continue  # emitted with its group's first cell
        reason = _why_not(group, seeds)
        if reason is not None:
            warnings.append(f"Table {c.table}, row {c.row!r}, column {c.column!r}: {len(group)} cells "
                            f"({', '.join(g.origin for g in group)}) not pooled as seed shards: {reason}")
            out.extend(group)
            continue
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


__all__ = ["pool_seed_shards", "pooled_mean_std", "recorded_seeds"]
