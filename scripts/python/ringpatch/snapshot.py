"""One ringpatch HDF5 snapshot as numpy arrays.

Owns the Python side of the "snapshot and initial-condition files" contract of
docs/file_formats.md: the `Snapshot` dataclass, `load()` (whole file) and `read_header()`
(attributes only, cheap). GADGET-style groups /Header, /Units, /PartType1,
/Aggregates, /RunParameters, /Code; everything in SI units. Nothing here walks
directories or plots.
"""
from __future__ import annotations

import dataclasses
import errno
import math
import os
from pathlib import Path
from typing import Any, Dict, Optional, Union

import h5py
import numpy as np

PathLike = Union[str, os.PathLike]

PARTICLE_GROUP = "PartType1"

# Dataset in /PartType1 -> (Snapshot field, shape of one row).
PARTICLE_DATASETS = {
    "Coordinates": ("coordinates", (3,)),
    "Velocities": ("velocities", (3,)),
    "Masses": ("masses", ()),
    "Radii": ("radii", ()),
    "ParticleIDs": ("ids", ()),
    "Spins": ("spins", (3,)),
    "AggregateIDs": ("aggregate_ids", ()),
    "CanonicalMomentumY": ("canonical_momentum_y", ()),
}
OPTIONAL_PARTICLE_DATASETS = {
    "Accelerations": ("accelerations", (3,)),
}

# The /Header attributes the properties below are computed from.
REQUIRED_HEADER = ("Time", "Step", "PatchSize", "OrbitalFrequency", "NumPart_ThisFile")

# GADGET keeps six particle types; ringpatch particles are type 1.
GADGET_TYPE = 1


def orbits(time: float, omega: float) -> float:
    """Time in orbital periods; NaN when the frame has no orbital frequency."""
    # omega == 0 (e.g. a periodic box without Hill terms) would otherwise print as "0 orbits".
    if not omega > 0.0:
        return math.nan
    return time * omega / (2.0 * math.pi)


@dataclasses.dataclass(frozen=True, eq=False)
class Snapshot:
    """Particles, aggregates and metadata of one snapshot file, rows as stored in the file."""

    path: Path
    coordinates: np.ndarray  # (N, 3) m, patch frame: x radial, y azimuthal, z vertical
    velocities: np.ndarray  # (N, 3) m/s, patch frame
    masses: np.ndarray  # (N,) kg
    radii: np.ndarray  # (N,) m
    ids: np.ndarray  # (N,) uint64 ParticleIDs
    spins: np.ndarray  # (N, 3) rad/s, space frame
    aggregate_ids: np.ndarray  # (N,) int64, -1 = free particle
    canonical_momentum_y: np.ndarray  # (N,) per unit mass, m/s
    accelerations: Optional[np.ndarray]  # (N, 3) m/s^2, only with output.accelerations
    aggregates: Dict[str, np.ndarray]  # /Aggregates datasets by name; {} if the group is absent
    header: Dict[str, Any]
    units: Dict[str, Any]
    parameters: Dict[str, Any]  # /RunParameters: "section.key" -> value, plus "parameter_file"
    code: Dict[str, Any]

    @property
    def n(self) -> int:
        return int(self.masses.shape[0])

    @property
    def time(self) -> float:
        return float(self.header["Time"])

    @property
    def step(self) -> int:
        return int(self.header["Step"])

    @property
    def patch_size(self) -> np.ndarray:
        """(lx, ly, lz) in m; a 0 means unbounded along that axis."""
        return np.asarray(self.header["PatchSize"], dtype=float)

    @property
    def omega(self) -> float:
        return float(self.header["OrbitalFrequency"])

    @property
    def orbits(self) -> float:
        return orbits(self.time, self.omega)

    @property
    def is_free(self) -> np.ndarray:
        """Boolean mask of particles that belong to no aggregate."""
        return self.aggregate_ids < 0

    def by_id(self) -> "Snapshot":
        """The same snapshot with particle rows sorted by ParticleIDs.

        Files written by several MPI ranks store particles in rank order, so
        compare runs or files through this, not by row.
        """
        order = np.argsort(self.ids, kind="stable")
        fields = [field for field, _ in PARTICLE_DATASETS.values()]
        if self.accelerations is not None:
            fields.append("accelerations")
        return dataclasses.replace(self, **{f: getattr(self, f)[order] for f in fields})

    def __repr__(self) -> str:
        # The default repr would print every array.
        return (f"Snapshot({str(self.path)!r}, N={self.n}, step={self.step}, "
                f"time={self.time:g} s, orbits={self.orbits:.4g})")


def _plain(value: Any) -> Any:
    """An HDF5 attribute value as plain Python (str, int, float, bool) or a numpy array."""
    if isinstance(value, (bytes, np.bytes_)):
        return value.decode("utf-8")  # fixed-length strings written by the C API
    if isinstance(value, np.ndarray):
        if value.ndim == 0:
            return _plain(value[()])
        if value.dtype.kind in "SOU":
            return [_plain(v) for v in value.tolist()]
        return value
    if isinstance(value, np.generic):
        return value.item()
    return value


def _attributes(obj: h5py.HLObject) -> Dict[str, Any]:
    return {name: _plain(value) for name, value in obj.attrs.items()}


def _open(path: PathLike) -> h5py.File:
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(errno.ENOENT, "no such snapshot file", str(path))
    if path.is_dir() or not h5py.is_hdf5(path):
        raise ValueError(f"{path}: not an HDF5 file")
    return h5py.File(path, "r")


def _group(f: h5py.File, name: str) -> h5py.Group:
    if name not in f or not isinstance(f[name], h5py.Group):
        raise ValueError(f"{f.filename}: missing group /{name} (not a ringpatch snapshot?)")
    return f[name]


def _header(f: h5py.File) -> Dict[str, Any]:
    header = _attributes(_group(f, "Header"))
    missing = [name for name in REQUIRED_HEADER if name not in header]
    if missing:
        raise ValueError(f"{f.filename}: /Header lacks attribute(s) {', '.join(missing)}")
    return header


def read_header(path: PathLike) -> Dict[str, Any]:
    """The /Header attributes of a snapshot without reading particle data."""
    with _open(path) as f:
        return _header(f)


def _read_rows(group: h5py.Group, name: str, row_shape: tuple, n: Optional[int]) -> np.ndarray:
    """Read dataset `name`, checking it has `n` rows of shape `row_shape`."""
    where = f"{group.file.filename}: /{group.name.strip('/')}/{name}"
    if name not in group:
        raise ValueError(f"{where}: missing dataset")
    data = group[name][()]
    if data.ndim != 1 + len(row_shape) or data.shape[1:] != row_shape:
        expected = "(N" + "".join(f", {s}" for s in row_shape) + ")"
        raise ValueError(f"{where}: shape {data.shape}, expected {expected}")
    if n is not None and data.shape[0] != n:
        raise ValueError(f"{where}: {data.shape[0]} rows, but Coordinates has {n}")
    return data


def _aggregates(f: h5py.File) -> Dict[str, np.ndarray]:
    if "Aggregates" not in f:
        return {}
    tables = {name: ds[()] for name, ds in f["Aggregates"].items() if isinstance(ds, h5py.Dataset)}
    rows = {name: (a.shape[0] if a.ndim else 0) for name, a in tables.items()}
    if len(set(rows.values())) > 1:
        raise ValueError(f"{f.filename}: /Aggregates datasets differ in length: {rows}")
    return tables


def load(path: PathLike) -> Snapshot:
    """Read a whole snapshot file.

    Raises FileNotFoundError if `path` does not exist and ValueError (naming
    the file and the group, attribute or dataset) if it is not a ringpatch
    snapshot or its datasets disagree in length.
    """
    with _open(path) as f:
        header = _header(f)
        particles = _group(f, PARTICLE_GROUP)
        n = _read_rows(particles, "Coordinates", (3,), None).shape[0]
        arrays = {field: _read_rows(particles, name, shape, n)
                  for name, (field, shape) in PARTICLE_DATASETS.items()}
        for name, (field, shape) in OPTIONAL_PARTICLE_DATASETS.items():
            arrays[field] = _read_rows(particles, name, shape, n) if name in particles else None
        counted = np.atleast_1d(header["NumPart_ThisFile"])
        if counted.shape[0] <= GADGET_TYPE or int(counted[GADGET_TYPE]) != n:
            raise ValueError(f"{f.filename}: /Header NumPart_ThisFile = {counted.tolist()} "
                             f"but /{PARTICLE_GROUP} holds {n} particles")
        return Snapshot(
            path=Path(path),
            aggregates=_aggregates(f),
            header=header,
            units=_attributes(f["Units"]) if "Units" in f else {},
            parameters=_attributes(f["RunParameters"]) if "RunParameters" in f else {},
            code=_attributes(f["Code"]) if "Code" in f else {},
            **arrays,
        )
