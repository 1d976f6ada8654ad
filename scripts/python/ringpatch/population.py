"""Aggregate populations over a run (Perrine 2011 §3.2, Fig. 3.3 in its simplest form).

Owns the per-snapshot census of bonded aggregates read from AggregateIDs — fraction of free
particles, number of aggregates (dumbbells included) and the largest aggregate — and its plot
against time. `ringpatch analyze` gives the full analysis (size distributions, optical depth, ...).
"""
from __future__ import annotations

from pathlib import Path
from typing import Dict, List, Optional, Sequence, Union

import numpy as np

from .plot import finish_figure
from .series import snapshot_paths
from .snapshot import Snapshot, load
from .tables import with_earlier

PathLike = Union[str, Path]


def census(snapshot: Snapshot) -> Dict[str, float]:
    """Free percentage, aggregate count and the largest aggregate of one snapshot.

    The largest aggregate is the one with the most members; its size is also given as the radius
    of a sphere of the members' total volume, (sum R_i^3)^(1/3).
    """
    ids = snapshot.aggregate_ids
    bonded = ids[ids >= 0]
    labels, counts = np.unique(bonded, return_counts=True)
    largest_members, largest_radius = 0, 0.0
    if labels.size:
        k = int(np.argmax(counts))
        largest_members = int(counts[k])
        radii = snapshot.radii[ids == labels[k]]
        largest_radius = float(np.cbrt(np.sum(radii ** 3)))
    return {
        "time": snapshot.time,
        "orbits": snapshot.orbits,
        "free_percent": 100.0 * float(np.sum(ids < 0)) / max(snapshot.n, 1),
        "n_aggregates": int(labels.size),
        "largest_members": largest_members,
        "largest_radius": largest_radius,
    }


def population_rows(run_dir: PathLike,
                    earlier: Optional[Sequence[Dict[str, float]]] = None) -> List[Dict[str, float]]:
    """census() of every snapshot of a run directory in snapshot order, after the rows of an
    `earlier` table (ringpatch.tables) from before its first snapshot."""
    rows: List[Dict[str, float]] = [census(load(path)) for _, path in snapshot_paths(run_dir)]
    if not rows:
        raise FileNotFoundError(f"no snapshot_NNNNN.h5 files in {run_dir}")
    return with_earlier(rows, earlier or [])


def population_series(run_dir: PathLike,
                      earlier: Optional[Sequence[Dict[str, float]]] = None) -> Dict[str, np.ndarray]:
    """population_rows() as columns."""
    rows = population_rows(run_dir, earlier)
    return {key: np.array([row[key] for row in rows]) for key in rows[0]}


def plot_population(run_dir: PathLike, png_path: PathLike, *, dpi: int = 120,
                    earlier: Optional[Sequence[Dict[str, float]]] = None) -> None:
    """Free %, number of aggregates and largest aggregate versus orbits; written atomically."""
    plot_population_rows(population_rows(run_dir, earlier), png_path, title=str(run_dir), dpi=dpi)


def plot_population_rows(rows: Sequence[Dict[str, float]], png_path: PathLike, *,
                         title: str = "", dpi: int = 120) -> None:
    """plot_population() of census() rows (a run's, or a table's: ringpatch.tables)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    s = {key: np.array([row[key] for row in rows]) for key in rows[0]}
    fig, axes = plt.subplots(3, 1, figsize=(6, 7), sharex=True)
    axes[0].plot(s["orbits"], s["free_percent"], "k-")
    axes[0].set_ylabel("free particles (%)")
    axes[1].plot(s["orbits"], s["n_aggregates"], "k-")
    axes[1].set_ylabel("aggregates")
    axes[2].plot(s["orbits"], s["largest_members"], "k-", label="members")
    axes[2].set_ylabel("largest (members)")
    twin = axes[2].twinx()
    twin.plot(s["orbits"], s["largest_radius"], "r--", label="(sum R^3)^(1/3)")
    twin.set_ylabel("largest radius (m)", color="r")
    axes[2].set_xlabel("time (orbits)")
    finish_figure(fig, png_path, title=title, dpi=dpi)
