"""Who heats a ring with aggregates: the dispersion of the bodies against the largest one's escape speed.

Owns the per-snapshot measures behind the reading "the large aggregates stir the rest" (Perrine
2011 §4.8: the scale height grows with R_max beyond ~20 m; Safronov 1972: the largest bodies stir
the others to a fraction of their escape speed):
- the velocity dispersion relative to the shear over particles, as `ringpatch analyze` gives it
  (every particle alike), and mass-weighted;
- over bodies: free particles and aggregate centres of mass (/Aggregates), mass-weighted;
- the members' rms velocity about their body's centre of mass, over all the mass. The three
  mass-weighted ones add up: sigma_mass^2 = bodies_sigma^2 + internal_rms^2 (a centre of mass
  moves at its members' mass-weighted mean), so the internal part is the aggregates' own
  rotation read as dispersion;
- the largest aggregate (most massive): members, the radius of the uniform sphere of its mass and
  mean moment of inertia, its escape speed, and sigma_x over that speed.
Velocities relative to the shear, u = v + (3/2) Omega x y-hat, do not change across the radial
boundary (x and v_y shift together), so neither bodies nor members need unwrapping.
"""
from __future__ import annotations

from pathlib import Path
from typing import Dict, List, Union

import numpy as np

from .plot import finish_figure
from .snapshot import Snapshot
from .units import GRAVITATIONAL_CONSTANT

PathLike = Union[str, Path]


def _shear_relative(positions: np.ndarray, velocities: np.ndarray, omega: float) -> np.ndarray:
    u = np.array(velocities, dtype=float, copy=True)
    u[:, 1] += 1.5 * omega * positions[:, 0]
    return u


def _dispersion(u: np.ndarray, weights: np.ndarray) -> np.ndarray:
    mean = np.average(u, axis=0, weights=weights)
    return np.sqrt(np.average((u - mean) ** 2, axis=0, weights=weights))


def stirring(snapshot: Snapshot) -> Dict[str, float]:
    """The measures above for one snapshot (SI units); NaN where there is no aggregate."""
    s = snapshot
    u = _shear_relative(s.coordinates, s.velocities, s.omega)
    free = s.is_free
    out: Dict[str, float] = {"time": s.time, "orbits": s.orbits,
                             "bonded_percent": 100.0 * float(np.mean(~free)) if s.n else 0.0}
    for axis, value in zip("xyz", _dispersion(u, np.ones(s.n))):
        out[f"sigma_{axis}"] = float(value)
    for axis, value in zip("xyz", _dispersion(u, s.masses)):
        out[f"sigma_mass_{axis}"] = float(value)
    table = s.aggregates
    ids = np.asarray(table.get("AggregateIDs", np.zeros(0, dtype=np.int64)))
    body_mass = np.asarray(table.get("Mass", np.zeros(0)))
    body_u = (_shear_relative(table["CentreOfMass"], table["Velocity"], s.omega)
              if ids.size else np.zeros((0, 3)))
    bodies_u = np.vstack([u[free], body_u])
    bodies_m = np.concatenate([s.masses[free], body_mass])
    for axis, value in zip("xyz", _dispersion(bodies_u, bodies_m)):
        out[f"bodies_sigma_{axis}"] = float(value)
    # Members about their centre of mass: each member's u less its body's.
    row_of = {int(i): k for k, i in enumerate(ids)}
    internal = np.zeros(3)
    for k in np.flatnonzero(~free):
        row = row_of.get(int(s.aggregate_ids[k]))
        if row is None:
            raise ValueError(f"{s.path}: particle {int(s.ids[k])} belongs to aggregate "
                             f"{int(s.aggregate_ids[k])}, which /Aggregates does not list")
        internal += s.masses[k] * (u[k] - body_u[row]) ** 2
    total = float(np.sum(s.masses))
    for axis, value in zip("xyz", np.sqrt(internal / total) if total > 0 else np.zeros(3)):
        out[f"internal_rms_{axis}"] = float(value)
    out.update(largest_members=0, largest_radius=np.nan, largest_escape_speed=np.nan,
               sigma_x_over_escape=np.nan)
    if ids.size:
        k = int(np.argmax(body_mass))
        mass = float(body_mass[k])
        # A uniform sphere has each principal moment (2/5) M R^2.
        radius = float(np.sqrt(5.0 * np.sum(table["PrincipalMoments"][k]) / (6.0 * mass)))
        escape = float(np.sqrt(2.0 * GRAVITATIONAL_CONSTANT * mass / radius))
        out.update(largest_members=int(table["NumMembers"][k]), largest_radius=radius,
                   largest_escape_speed=escape, sigma_x_over_escape=out["sigma_x"] / escape)
    return out


def plot_stirring(rows: List[Dict[str, float]], png_path: PathLike, *, title: str = "",
                  dpi: int = 120) -> None:
    """stirring() rows against orbits: the dispersions (particles, bodies, members about their
    centres) with the largest body's escape speed, and sigma_x over that speed; atomic PNG."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = np.array([r["orbits"] for r in rows])
    column = {key: np.array([r[key] for r in rows]) * 1e3
              for key in ("sigma_x", "bodies_sigma_x", "internal_rms_x", "largest_escape_speed")}
    fig, axes = plt.subplots(2, 1, figsize=(6, 6), sharex=True)
    axes[0].plot(t, column["sigma_x"], "k-", label="sigma_x, particles")
    axes[0].plot(t, column["bodies_sigma_x"], "b--", label="sigma_x, bodies")
    axes[0].plot(t, column["internal_rms_x"], "g:", label="members about their centres (x)")
    axes[0].plot(t, column["largest_escape_speed"], "r-", label="v_esc of the largest body")
    axes[0].set_ylabel("speed (mm/s)")
    axes[0].legend(fontsize=8)
    axes[1].plot(t, [r["sigma_x_over_escape"] for r in rows], "k-")
    axes[1].set_ylabel("sigma_x / v_esc(largest)")
    axes[1].set_xlabel("time (orbits)")
    finish_figure(fig, png_path, title=title, dpi=dpi)
