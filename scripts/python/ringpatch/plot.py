"""Face-on pictures of the patch, as in Perrine (2011) Fig. 1.2.

Owns the face-on view: the patch seen from +z, x (radial) to the right, y
(azimuthal) up, every particle a disc of its true radius in metres. `draw_face_on`
draws onto any matplotlib Axes (notebooks), free particles first (light grey) and
bonded aggregates over them, each body in its own colour (ringpatch.colours;
Perrine (2011) Figs. 4.1, 4.2); `plot_face_on` renders a PNG file off-screen with
Agg and never touches pyplot's global state.
"""
from __future__ import annotations

import os
from pathlib import Path
from typing import Union

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import EllipseCollection
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle

from .colours import particle_colours
from .files import write_atomically
from .snapshot import PathLike, Snapshot, load

SnapshotLike = Union[Snapshot, str, os.PathLike]


def _as_snapshot(snapshot: SnapshotLike) -> Snapshot:
    return snapshot if isinstance(snapshot, Snapshot) else load(snapshot)


def _extent(snapshot: Snapshot) -> np.ndarray:
    """(lx, ly) shown: the patch, or the particles' extent along an unbounded axis."""
    size = snapshot.patch_size[:2].copy()
    for axis in (0, 1):
        if not size[axis] > 0.0:
            reach = np.abs(snapshot.coordinates[:, axis]) + snapshot.radii
            size[axis] = 2.0 * reach.max() if snapshot.n else 1.0
    return size


def title(snapshot: Snapshot) -> str:
    """"t = ... orbits, N = ..." over "F% free, K aggregates (largest M members)" (seconds when
    the frame has no orbit); the population is ringpatch.population.census's."""
    from .population import census  # population draws with this module's finish_figure

    when = (f"t = {snapshot.time:.6g} s" if np.isnan(snapshot.orbits)
            else f"t = {snapshot.orbits:.3f} orbits")
    c = census(snapshot)
    k = c["n_aggregates"]
    population = f"{c['free_percent']:.1f}% free, {k} aggregate{'' if k == 1 else 's'}"
    if k:
        population += f" (largest {c['largest_members']} members)"
    return f"{when}, N = {snapshot.n}\n{population}"


def draw_face_on(snapshot: SnapshotLike, ax: Axes, *, boundary: bool = True) -> EllipseCollection:
    """Draw the snapshot onto `ax`; returns the collection of particle discs."""
    snapshot = _as_snapshot(snapshot)
    # Free particles first, so that bonded aggregates are drawn over them (Figs. 4.1, 4.2).
    order = np.argsort(~snapshot.is_free, kind="stable")
    diameters = 2.0 * snapshot.radii[order]
    # units="xy": widths are in data units, so with equal aspect the discs have
    # the particles' true size whatever the figure size or dpi.
    discs = EllipseCollection(
        diameters, diameters, np.zeros(snapshot.n), units="xy",
        offsets=snapshot.coordinates[order, :2], offset_transform=ax.transData,
        facecolors=particle_colours(snapshot.aggregate_ids)[order], linewidths=0,
    )
    ax.add_collection(discs, autolim=False)
    lx, ly = _extent(snapshot)
    if boundary and np.all(snapshot.patch_size[:2] > 0.0):
        ax.add_patch(Rectangle((-lx / 2, -ly / 2), lx, ly, fill=False, linestyle="--",
                               linewidth=0.8, edgecolor="0.5"))
    # A margin of one radius keeps particles that straddle the boundary whole.
    margin = float(snapshot.radii.max()) if snapshot.n else 0.0
    ax.set_xlim(-lx / 2 - margin, lx / 2 + margin)
    ax.set_ylim(-ly / 2 - margin, ly / 2 + margin)
    ax.set_aspect("equal")
    ax.set_xlabel("x (radial) [m]")
    ax.set_ylabel("y (azimuthal) [m]")
    ax.set_title(title(snapshot))
    return discs


def plot_face_on(snapshot: SnapshotLike, png_path: PathLike, *, dpi: int = 150,
                 height_inches: float = 8.0) -> Path:
    """Write a face-on PNG of `snapshot` (a Snapshot or a snapshot file) to `png_path`.

    The file appears complete or not at all: it is rendered to a temporary
    name in the same directory and renamed over `png_path`.
    """
    snapshot = _as_snapshot(snapshot)
    png_path = Path(png_path)
    lx, ly = _extent(snapshot)
    # The plot area follows the patch's aspect; 2 inches leave room for labels.
    width_inches = float(np.clip(height_inches * lx / ly, 2.0, 4.0 * height_inches)) + 2.0
    figure = Figure(figsize=(width_inches, height_inches), layout="constrained")
    FigureCanvasAgg(figure)
    draw_face_on(snapshot, figure.add_subplot())
    save_png(figure, png_path, dpi=dpi)
    return png_path


def save_png(figure, png_path: PathLike, *, dpi: int = 120) -> Path:
    """Writes `figure` to `png_path` completely or not at all (a temporary name, then a rename)."""
    return write_atomically(png_path, lambda out: figure.savefig(out, format="png", dpi=dpi))


def finish_figure(figure, png_path: PathLike, *, title: str = "", dpi: int = 120) -> Path:
    """Titles and lays out `figure`, writes it (save_png) and closes it, written or not."""
    import matplotlib.pyplot as plt

    try:
        figure.suptitle(title)
        figure.tight_layout()
        return save_png(figure, png_path, dpi=dpi)
    finally:
        plt.close(figure)
