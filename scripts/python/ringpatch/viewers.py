"""Open a ringpatch snapshot in yt or pynbody with SI units and every particle inside the domain.

Owns `to_yt` and `to_pynbody`. Both packages are optional: each is imported only when its
function is called.

Why functions and not a plain `yt.load(path)`: yt's GADGET HDF5 reader (GadgetHDF5Dataset, yt 4)
takes its domain from /Header/BoxSize as [0, BoxSize)^3 and its units from the `unit_base=`
keyword alone (it reads /Units only for OWLS/EAGLE files, which it then treats as cosmological),
defaulting to kpc, 1e10 Msun and km/s. A ringpatch patch is centred on the origin, so no header
attribute can move yt's domain there, and yt silently drops particles outside an explicit
bounding box (x on its right edge included). `to_yt` therefore passes `bounding_box=` (x, y from
/Header/PatchSize, z from the particles; upper edges a hair above particles that lie within
rounding of them, which yt's index mishandles) and `unit_base=` (from the file's /Units).
pynbody's GADGET HDF5 reader does read /Units, so `pynbody.load(path)` gives positions that
convert exactly to metres and masses to kilograms; but because /Header carries HubbleParam it
treats the file as cosmological (units with factors a and h**-1, both 1 here, and
properties["time"] a cosmological age, 9.78 Gyr, instead of /Header/Time). `to_pynbody` removes
those: units m, m/s, kg, time in s.
"""
from __future__ import annotations

import math
import warnings
from typing import Any, Optional

import numpy as np

from .snapshot import PARTICLE_GROUP, PathLike, _attributes, _group, _header, _open, _read_rows

# /Units attributes -> yt's unit_base keys; yt derives its time unit as length / velocity.
UNIT_KEYS = ("UnitLength_in_cm", "UnitMass_in_g", "UnitVelocity_in_cm_per_s")
# Default half-height of yt's domain, as a multiple of the highest particle's top, max(|z| + R).
Z_MARGIN = 1.5
# Least gap, in domain widths, between a particle and yt's upper domain edge (see bounding_box).
EDGE_GUARD = 1e-9
# /PartType1 datasets pynbody reads without units (no VarDescription attribute) -> their SI unit
# and that unit's powers of the file's length, velocity and time units.
PYNBODY_UNITS = {"Radii": ("m", 1, 0, 0), "Spins": ("s**-1", 0, 0, -1),
                 "CanonicalMomentumY": ("m s**-1", 0, 1, 0),
                 "Accelerations": ("m s**-2", 0, 1, -1)}


def _file_units(f) -> dict:
    units = _attributes(_group(f, "Units"))
    missing = [key for key in UNIT_KEYS + ("UnitTime_in_s",) if key not in units]
    if missing:
        raise ValueError(f"{f.filename}: /Units lacks attribute(s) {', '.join(missing)}")
    implied_time = units["UnitLength_in_cm"] / units["UnitVelocity_in_cm_per_s"]
    if not math.isclose(implied_time, units["UnitTime_in_s"], rel_tol=1e-12):
        raise ValueError(f"{f.filename}: /Units/UnitTime_in_s = {units['UnitTime_in_s']} but "
                         f"UnitLength_in_cm / UnitVelocity_in_cm_per_s = {implied_time}; yt "
                         "derives the time unit from the latter")
    return units


def bounding_box(path: PathLike, z_half_height: Optional[float] = None,
                 z_margin: float = Z_MARGIN) -> np.ndarray:
    """yt's domain for a snapshot, (3, 2) in the file's length unit (m): x, y the patch
    [-L/2, L/2) from /Header/PatchSize, z symmetric, +-`z_half_height`, by default `z_margin`
    times the highest particle's top max(|z| + R). Widened in x or y only where particles lie
    on or beyond the patch's upper edge or below its lower one (a scene without boundaries),
    since yt would drop them, and by EDGE_GUARD widths where a particle lies that close below
    an upper edge (a yt index bug).

    Raises ValueError if a given `z_half_height` leaves particles outside (yt would drop them)."""
    with _open(path) as f:
        header = _header(f)
        group = _group(f, PARTICLE_GROUP)
        xyz = _read_rows(group, "Coordinates", (3,), None)
        radii = _read_rows(group, "Radii", (), len(xyz))
    patch = np.asarray(header["PatchSize"], dtype=float)
    pad = float(radii.max()) if len(radii) and radii.max() > 0 else 1.0
    box = np.zeros((3, 2))
    for k in (0, 1):
        low, high = -0.5 * patch[k], 0.5 * patch[k]
        if len(xyz) and xyz[:, k].min() < low:
            low = float(xyz[:, k].min()) - pad
        if len(xyz) and xyz[:, k].max() >= high:
            high = float(xyz[:, k].max()) + pad
        if not high > low:  # no patch and no particles along k
            low, high = -pad, pad
        box[k] = low, high
    top = float(np.max(np.abs(xyz[:, 2]) + radii)) if len(xyz) else 0.0
    if z_half_height is None:
        fallback = 0.5 * max(float(header.get("BoxSize", 0.0)), 2 * pad)  # no particles, no radii
        z_half_height = z_margin * top if top > 0 else fallback
    elif len(xyz) and not np.abs(xyz[:, 2]).max() < z_half_height:
        raise ValueError(f"{path}: z_half_height = {z_half_height} m, but particles reach "
                         f"|z| = {np.abs(xyz[:, 2]).max():g} m; yt drops particles outside "
                         "its domain")
    box[2] = -z_half_height, z_half_height
    for k in range(3):
        # yt 4's particle index takes a particle's cell as int((x - left) / dds) without a
        # clamp: one within rounding of the upper edge gets the cell past the last and
        # corrupts memory (a segfault later). Keep every particle EDGE_GUARD widths below it.
        width = box[k, 1] - box[k, 0]
        if len(xyz) and xyz[:, k].max() > box[k, 1] - EDGE_GUARD * width:
            box[k, 1] = float(xyz[:, k].max()) + EDGE_GUARD * width
    return box


def _sphere_radius(field, data):
    # /PartType1/Radii is in code length (m); yt, not knowing the name, reads it dimensionless.
    return data.ds.arr(data[field.name[0], "Radii"].d, "code_length")


def to_yt(path: PathLike, *, z_half_height: Optional[float] = None, z_margin: float = Z_MARGIN,
          **load_kwargs: Any):
    """A yt dataset of a snapshot: lengths in m, masses in kg, velocities in m/s, time in s, and
    every particle inside the domain (see `bounding_box` for the domain and its z keywords; pass
    the same `z_half_height` to give every snapshot of a series one domain).

    Fields: yt's usual ("PartType1" or "all", "particle_position"/"particle_mass"/
    "particle_velocity"...), and ("PartType1" or "all", "particle_sphere_radius") in m from
    /PartType1/Radii (yt's own "particle_radius" is the distance from a centre). Other datasets
    (Spins, AggregateIDs, ...) come as on disk, dimensionless. The domain is not periodic for yt:
    the sliding patch's images are sheared, which no yt periodicity describes.
    Other keywords go to yt's GadgetHDF5Dataset (e.g. unit_system, default "mks")."""
    from yt.frontends.gadget.api import GadgetHDF5Dataset

    with _open(path) as f:
        units = _file_units(f)
        if "NumFilesPerSnapshot" not in _group(f, "Header").attrs:
            raise ValueError(f"{path}: /Header lacks NumFilesPerSnapshot, which yt's GADGET "
                             "reader needs (ringpatch writes it; for another file add it: "
                             "h5py.File(path, 'a')['Header'].attrs['NumFilesPerSnapshot'] = 1)")
    load_kwargs.setdefault("bounding_box", bounding_box(path, z_half_height, z_margin))
    load_kwargs.setdefault("unit_base", {key: float(units[key]) for key in UNIT_KEYS})
    load_kwargs.setdefault("unit_system", "mks")
    # A class of its own, not yt.load's guess among yt's many GADGET-like readers.
    ds = GadgetHDF5Dataset(str(path), **load_kwargs)
    # yt converts these for display to kpc and Msun; the quantities are unchanged.
    ds.length_unit.convert_to_units("m")
    ds.mass_unit.convert_to_units("kg")
    ds.velocity_unit.convert_to_units("m/s")
    ds.time_unit.convert_to_units("s")
    for ptype in (PARTICLE_GROUP, "all"):
        ds.add_field((ptype, "particle_sphere_radius"), function=_sphere_radius,
                     sampling_type="particle", units="m")
    return ds


def to_pynbody(path: PathLike):
    """A pynbody snapshot of a ringpatch file, every array read, with "pos" in m, "vel" in m/s,
    "mass" in kg, "Radii" in m, "Spins" in rad/s (PYNBODY_UNITS), properties["time"] =
    /Header/Time in s, and no "boxsize" (pynbody's periodic wrapping assumes a cube from the
    origin, which the sheared, centred, lx x ly patch is not; /Header/PatchSize stays in
    properties["PatchSize"]). All particles are family dm (GADGET type 1)."""
    import pynbody

    with _open(path) as f:
        header = _header(f)
        units = _file_units(f)
    with warnings.catch_warnings():
        # The a and h factors it warns about are removed below; PYNBODY_UNITS gives the rest.
        warnings.filterwarnings("ignore", message="Unable to find cosmological factors",
                                category=UserWarning)
        warnings.filterwarnings("ignore", message="Unable to infer units from HDF attributes",
                                category=UserWarning)
        # Files without HubbleParam: pynbody computes an age from a default cosmology.
        warnings.filterwarnings("ignore", message="Assuming default value for property",
                                category=RuntimeWarning)
        snap = pynbody.load(str(path))
        snap.physical_units(distance="m", velocity="m s**-1", mass="kg")
        for name, unit in (("pos", "m"), ("vel", "m s**-1"), ("mass", "kg")):
            snap[name].convert_units(unit)
        for name in snap.loadable_keys():  # all now, so that no later access warns
            snap[name]
        for name, (unit, length, velocity, time) in PYNBODY_UNITS.items():
            if name in snap.keys():
                factor = ((units["UnitLength_in_cm"] / 100) ** length
                          * (units["UnitVelocity_in_cm_per_s"] / 100) ** velocity
                          * units["UnitTime_in_s"] ** time)
                snap[name].units = pynbody.units.Unit(f"{factor!r} {unit}")
                snap[name].convert_units(unit)
        # Instead of the cosmological age pynbody computed.
        snap.properties["time"] = float(header["Time"]) * units["UnitTime_in_s"] * pynbody.units.s
    snap.properties.pop("boxsize", None)
    return snap
