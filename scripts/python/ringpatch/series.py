"""The snapshots of one run directory, in output order.

Owns the file-naming rule of a run directory (docs/command_line.md: `snapshot_NNNNN.h5`,
NNNNN = output index, 00000 = initial state) and iteration over it. Checkpoints,
the XDMF sidecar and half-written temporary files are not snapshots and are skipped.
"""
from __future__ import annotations

import errno
import re
from pathlib import Path
from typing import Iterator, List, Tuple

from .snapshot import PathLike, Snapshot, load

# fullmatch: "snapshot_00003.h5.tmp" (a file being written) must not match.
SNAPSHOT_NAME = re.compile(r"snapshot_(\d+)\.h5")


def snapshot_paths(directory: PathLike) -> List[Tuple[int, Path]]:
    """(index, path) of every snapshot in `directory`, sorted by index."""
    directory = Path(directory)
    if not directory.is_dir():
        raise FileNotFoundError(errno.ENOENT, "no such run directory", str(directory))
    found = []
    for path in directory.iterdir():
        match = SNAPSHOT_NAME.fullmatch(path.name)
        if match and path.is_file():
            found.append((int(match.group(1)), path))
    # Numeric, not lexical: indices may outgrow five digits.
    found.sort()
    return found


def series(directory: PathLike) -> Iterator[Snapshot]:
    """Iterate over the snapshots of a run in index order, reading each only when reached."""
    # Listed now so that a wrong directory fails at the call, not at the first next().
    paths = snapshot_paths(directory)
    return (load(path) for _, path in paths)


def last_snapshot(directory: PathLike) -> Snapshot:
    """The snapshot with the highest index in `directory`."""
    paths = snapshot_paths(directory)
    if not paths:
        raise FileNotFoundError(errno.ENOENT, "no snapshot_NNNNN.h5 files in run directory",
                                str(directory))
    return load(paths[-1][1])
