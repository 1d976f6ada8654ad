"""ringpatch.collisions: the collision log of a run (`output.collision_log = true`).

The C++ code writes `collision_log_SSSSSSSSSS.h5` (S = the step it was written at) beside every
snapshot and checkpoint, each holding the collisions since the previous one (src/io/collision_log.hpp).
`collision_log(run_dir)` joins them into one table sorted by time: the raw material for
impact-speed distributions.
"""
from __future__ import annotations

import re
from pathlib import Path
from typing import Dict, Union

import h5py
import numpy as np

COLUMNS = ("Time", "FirstID", "SecondID", "NormalSpeed", "Outcome", "ImageX")
OUTCOMES = {0: "bounce", 1: "bounce while overlapping", 2: "backstep", 3: "adjusted apart",
            4: "merge", 5: "liberation", 6: "rigid-body bounce"}
_NAME = re.compile(r"^collision_log_(\d{10})\.h5$")


def collision_log(run_dir: Union[str, Path]) -> Dict[str, np.ndarray]:
    """Every logged collision of the run in `run_dir`, as columns keyed by COLUMNS, time-sorted."""
    files = sorted(p for p in Path(run_dir).iterdir() if _NAME.match(p.name))
    parts = {name: [] for name in COLUMNS}
    for path in files:
        with h5py.File(path, "r") as f:
            group = f["Collisions"]
            for name in COLUMNS:
                parts[name].append(np.asarray(group[name][...]))
    table = {name: (np.concatenate(chunks) if chunks else np.zeros(0)) for name, chunks in parts.items()}
    order = np.lexsort((table["SecondID"], table["FirstID"], table["Time"]))
    return {name: column[order] for name, column in table.items()}
