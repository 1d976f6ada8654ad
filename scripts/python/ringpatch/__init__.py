"""ringpatch: read and plot the HDF5 snapshots written by the ringpatch C++ code.

Owns only the public names; each concept lives in its own module:
snapshot (one file), series (a run directory), collisions (the collision log), colours,
files (atomic writes), plot (face-on view), population (aggregate census per snapshot), stirring (bodies' dispersion against
the largest one's escape speed), tables (their rows as CSV, for runs continued elsewhere), units (characteristic scales), plots (suite figures),
viewers (a snapshot opened in yt or pynbody, SI units; both imported only when called), __main__ (the `python -m ringpatch` command line).
"""
from .collisions import collision_log
from .colours import FREE_COLOUR, aggregate_colours, particle_colours
from .plot import draw_face_on, plot_face_on
from .population import (census, plot_population, plot_population_rows, population_rows,
                         population_series)
from .series import last_snapshot, series, snapshot_paths
from .snapshot import Snapshot, load, read_header
from .stirring import stirring
from .viewers import to_pynbody, to_yt
from . import plots, tables, units

__all__ = [
    "FREE_COLOUR", "Snapshot", "aggregate_colours", "census", "collision_log", "draw_face_on", "last_snapshot",
    "load", "particle_colours", "plot_face_on", "plot_population", "plot_population_rows", "population_rows",
    "population_series", "read_header", "series",
    "plots", "snapshot_paths", "stirring", "tables", "to_pynbody", "to_yt", "units",
]
