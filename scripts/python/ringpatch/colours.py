"""Which colour each particle is drawn in.

Owns the colour convention of face-on plots (after Perrine 2011, Fig. 1.2):
free particles green, each aggregate its own non-green colour. The aggregate
colour depends only on the aggregate id, so an aggregate keeps its colour from
one snapshot (and one process) to the next.
"""
from __future__ import annotations

import numpy as np
from matplotlib.colors import hsv_to_rgb, to_rgba

FREE_COLOUR = "#2ca02c"  # matplotlib's tab:green

# Hues (fractions of the colour circle) kept clear of green so that no
# aggregate can be mistaken for free particles.
GREEN_HUES = (70.0 / 360.0, 170.0 / 360.0)

# Fibonacci hashing: multiplying by 2^64/phi spreads consecutive ids evenly
# around the circle (the golden-ratio sequence) in exact integer arithmetic.
_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_SATURATION = 0.85
# Two brightness levels, alternating with the id, separate neighbours further.
_VALUES = (0.95, 0.7)


def aggregate_colours(aggregate_ids: np.ndarray) -> np.ndarray:
    """RGBA rows (K, 4) for aggregate ids >= 0; never green, same id -> same colour."""
    ids = np.asarray(aggregate_ids, dtype=np.int64)
    if np.any(ids < 0):
        raise ValueError("aggregate ids must be >= 0 (negative ids mark free particles)")
    hashed = ids.astype(np.uint64) * _GOLDEN  # wraps modulo 2^64 by design
    u = (hashed >> np.uint64(11)).astype(np.float64) / float(2**53)  # in [0, 1)
    low, high = GREEN_HUES
    hue = u * (1.0 - (high - low))
    hue = np.where(hue < low, hue, hue + (high - low))
    value = np.where(ids % 2 == 0, _VALUES[0], _VALUES[1])
    hsv = np.stack([hue, np.full_like(hue, _SATURATION), value], axis=-1)
    rgba = np.ones(ids.shape + (4,))
    rgba[..., :3] = hsv_to_rgb(hsv)
    return rgba


def particle_colours(aggregate_ids: np.ndarray) -> np.ndarray:
    """RGBA rows (N, 4): FREE_COLOUR where the id is negative, else the aggregate's colour."""
    ids = np.asarray(aggregate_ids, dtype=np.int64)
    rgba = np.empty(ids.shape + (4,))
    free = ids < 0
    rgba[free] = to_rgba(FREE_COLOUR)
    rgba[~free] = aggregate_colours(ids[~free])
    return rgba
