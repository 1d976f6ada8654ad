"""Writing an output file completely or not at all.

Owns the temporary-name-then-rename rule of every file the package writes (PNG figures, CSV
tables): a good file is never replaced by a partial one, and a failed write leaves nothing behind.
"""
from __future__ import annotations

import os
import secrets
from pathlib import Path
from typing import BinaryIO, Callable, Union

PathLike = Union[str, Path]


def write_atomically(path: PathLike, write: Callable[[BinaryIO], None]) -> Path:
    """Calls write(stream) on a temporary file beside `path`, then renames it to `path`."""
    path = Path(path)
    # Opened with "x" rather than mkstemp so the file gets the usual umask permissions.
    temporary = path.with_name(f".{path.name}.{os.getpid()}.{secrets.token_hex(4)}.tmp")
    try:
        with open(temporary, "xb") as out:
            write(out)
        os.replace(temporary, path)
    except BaseException:
        temporary.unlink(missing_ok=True)
        raise
    return path
