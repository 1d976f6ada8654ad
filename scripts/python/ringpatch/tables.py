"""Per-snapshot measures kept as CSV tables, so a run continued elsewhere keeps its history.

Owns the CSV form of the row lists of `population` and `stirring` (one dict of numbers per
snapshot, with "time" in seconds): writing them atomically, reading them back, and joining an
earlier table to the rows of the snapshots at hand. A long run continued from a checkpoint on
another machine (a cluster's purged scratch, a new session's machine) has lost its earlier
snapshots; their rows, kept as a table, let its figures span the whole run.
"""
from __future__ import annotations

import csv
import io
import math
from pathlib import Path
from typing import Dict, List, Sequence, Union

from .files import write_atomically

PathLike = Union[str, Path]
Row = Dict[str, float]


def write_rows(rows: Sequence[Row], path: PathLike) -> Path:
    """Rows as CSV (the first row's keys as header, numbers at full precision); written to a
    temporary name and renamed, so a good table is never replaced by a partial one."""
    path = Path(path)
    if not rows:
        raise ValueError(f"{path}: no rows to write")
    keys = list(rows[0])
    text = io.StringIO()
    writer = csv.writer(text, lineterminator="\n")
    writer.writerow(keys)
    for row in rows:
        writer.writerow([repr(float(row[k])) if isinstance(row[k], float) else row[k] for k in keys])
    return write_atomically(path, lambda out: out.write(text.getvalue().encode()))


def read_rows(path: PathLike) -> List[Row]:
    """The rows of write_rows(); integers stay integers. A malformed table names its line."""
    path = Path(path)
    with open(path, newline="") as handle:
        reader = csv.reader(handle)
        keys = next(reader, None)
        if not keys or "time" not in keys or "orbits" not in keys:
            raise ValueError(f"{path}: line 1: expected a header with 'time' and 'orbits'")
        rows = []
        for line, values in enumerate(reader, start=2):
            if len(values) != len(keys):
                raise ValueError(f"{path}: line {line}: expected {len(keys)} values, "
                                 f"found {len(values)}")
            row: Row = {}
            for key, value in zip(keys, values):
                try:
                    row[key] = int(value)
                except ValueError:
                    try:
                        row[key] = float(value)
                    except ValueError:
                        raise ValueError(f"{path}: line {line}: {key} = {value!r} is not a "
                                         "number") from None
            rows.append(row)
    return rows


def with_earlier(rows: Sequence[Row], earlier: Sequence[Row]) -> List[Row]:
    """The earlier table's rows from before the first of `rows` (by time), then `rows`: the
    snapshots at hand win where both have a time."""
    if not rows:
        return list(earlier)
    first = min(float(r["time"]) for r in rows)
    before = [r for r in earlier if float(r["time"]) < first and not math.isclose(
        float(r["time"]), first, rel_tol=1e-12, abs_tol=1e-9)]
    return sorted(before, key=lambda r: float(r["time"])) + list(rows)
