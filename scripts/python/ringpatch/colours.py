"""Which colour each particle is drawn in.

Owns the colour convention of face-on plots: free particles light grey, the members of each
bonded aggregate in their body's colour from a qualitative palette cycled by aggregate id, so
that a body keeps its colour from one snapshot (and one process) to the next.
"""
from __future__ import annotations

import numpy as np
from matplotlib.colors import to_rgba

FREE_COLOUR = "#d3d3d3"  # light grey: the free particles are the background of the picture

# matplotlib's tab10 without its grey (which free particles would be confused with): saturated
# colours far from light grey and from each other. Aggregate ids are handed out in sequence, so
# bodies made one after the other get different colours; ids PALETTE_SIZE apart share one.
AGGREGATE_PALETTE = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                     "#8c564b", "#e377c2", "#bcbd22", "#17becf")
PALETTE_SIZE = len(AGGREGATE_PALETTE)
_PALETTE_RGBA = np.array([to_rgba(c) for c in AGGREGATE_PALETTE])


def aggregate_colours(aggregate_ids: np.ndarray) -> np.ndarray:
    """RGBA rows (K, 4) for aggregate ids >= 0: AGGREGATE_PALETTE[id mod PALETTE_SIZE]."""
    ids = np.asarray(aggregate_ids, dtype=np.int64)
    if np.any(ids < 0):
        raise ValueError("aggregate ids must be >= 0 (negative ids mark free particles)")
    return _PALETTE_RGBA[ids % PALETTE_SIZE]


def particle_colours(aggregate_ids: np.ndarray) -> np.ndarray:
    """RGBA rows (N, 4): FREE_COLOUR where the id is negative, else the aggregate's colour."""
    ids = np.asarray(aggregate_ids, dtype=np.int64)
    rgba = np.empty(ids.shape + (4,))
    free = ids < 0
    rgba[free] = to_rgba(FREE_COLOUR)
    rgba[~free] = aggregate_colours(ids[~free])
    return rgba
